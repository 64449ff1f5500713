# The studio: fenestra_imgui_backends (Dear ImGui's GLFW + OpenGL3 backends compiled from the
# Debian package's sources, not copied into the tree), fenestra_studio (everything of the app but
# main, so tests and the benchmark link it) and the fenestra executable.
set(FENESTRA_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends CACHE PATH "Dear ImGui backend sources")
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui stb)
add_library(fenestra_imgui_backends STATIC
  ${FENESTRA_IMGUI_BACKENDS}/imgui_impl_glfw.cpp
  ${FENESTRA_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_include_directories(fenestra_imgui_backends SYSTEM PUBLIC /usr/include/imgui /usr/include/imgui/backends)
target_link_libraries(fenestra_imgui_backends PUBLIC PkgConfig::IMGUI glfw ${CMAKE_DL_LIBS})
if(FENESTRA_SANITIZE)
  # Debian's imgui_impl_opengl3_loader.h fills its 53-entry `ptr` array from 54 names (the 54th
  # lands in the union's larger struct): UBSan's bounds check aborts every studio at
  # ImGui_ImplOpenGL3_Init. Only that check, only for the Debian backend sources (issue 15).
  target_compile_options(fenestra_imgui_backends PRIVATE -fno-sanitize=bounds)
endif()

file(GLOB STUDIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM STUDIO_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(fenestra_studio STATIC ${STUDIO_SOURCES})
target_link_libraries(fenestra_studio PUBLIC fenestra_render fenestra_algo fenestra_model fenestra_imgui_backends)
fenestra_target_warnings(fenestra_studio)

add_executable(fenestra main.cpp)
target_link_libraries(fenestra PRIVATE fenestra_studio CLI11::CLI11)
fenestra_target_warnings(fenestra)
fenestra_uses_io_modules(fenestra)
# main.cpp only parses the command line (CLI11, header-only) and starts the studio: -O1 in
# optimised builds, -O0 in the sanitized one, as the CLI's command files (src/cli/CMakeLists.txt).
if(FENESTRA_SANITIZE)
  target_compile_options(fenestra PRIVATE -O0)
elseif(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
  target_compile_options(fenestra PRIVATE -O1)
endif()
# The scan viewer (scan_view.cpp, scan_actions.cpp) reads point clouds and meshes.
target_link_libraries(fenestra_studio PUBLIC fenestra_io)
