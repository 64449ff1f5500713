# fenestra_render: the OpenGL 3.3 core engine (engine.h), the façade and preview renderers, and
# (issue 4) point-cloud/mesh views and Embree picking. Shaders come from shaders/*.glsl, embedded
# at build time into render/embedded_shaders.h.
find_package(glfw3 REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
include(FenestraEmbedShaders)
file(GLOB_RECURSE RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fenestra_render STATIC ${RENDER_SOURCES})
fenestra_embed_shaders(fenestra_render ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(fenestra_render
  PUBLIC fenestra_algo fenestra_model PkgConfig::EPOXY glfw)
fenestra_target_warnings(fenestra_render)
# Embree picking (embree_picking.cpp); Embree stays private to the render layer.
find_package(embree 3 REQUIRED)
target_link_libraries(fenestra_render PRIVATE embree)
