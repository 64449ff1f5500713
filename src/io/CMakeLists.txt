# fenestra_io: point-cloud and mesh file formats (PLY, XYZ/TXT/PTS/CSV, LAS, PCD, OBJ, OFF,
# CityGML, CityJSON). Depends on the model's data types; no GL.
find_package(tinyobjloader REQUIRED)
# The _double build of the same library: OBJ exports of georeferenced models (UTM, ~10^6 m) lose
# centimetres in float.
# libcitygml's CMake config lists libgdal.so, libGLU.so and libxerces-c.so for linking, which would
# drag in libgdal-dev and friends although libcitygml.so already records those as its own runtime
# dependencies. We link the library alone.
find_library(FENESTRA_CITYGML_LIBRARY NAMES citygml REQUIRED)
find_path(FENESTRA_CITYGML_INCLUDE_DIR citygml/citygml.h PATH_SUFFIXES citygml REQUIRED)
add_library(fenestra_libcitygml INTERFACE)
target_link_libraries(fenestra_libcitygml INTERFACE ${FENESTRA_CITYGML_LIBRARY})
target_include_directories(fenestra_libcitygml SYSTEM INTERFACE ${FENESTRA_CITYGML_INCLUDE_DIR})
# Everything that needs libcitygml is built into the module below (citygml_io.h); fenestra_io
# itself never links it, so no process maps libcitygml until it reads a CityGML file.
set(FENESTRA_CITYGML_MODULE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/citygml_io.cpp ${CMAKE_CURRENT_SOURCE_DIR}/citygml_model.cpp)
file(GLOB_RECURSE IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM IO_SOURCES ${FENESTRA_CITYGML_MODULE_SOURCES})
add_library(fenestra_io STATIC ${IO_SOURCES})
target_link_libraries(fenestra_io PUBLIC fenestra_model PRIVATE tinyobjloader::tinyobjloader_double ${CMAKE_DL_LIBS})
fenestra_target_warnings(fenestra_io)
# Image files (image_io.cpp): libpng and libjpeg-turbo directly, stb_image for the rare formats.
# They replace OpenCV's imgcodecs, whose GDAL and codec dependencies cost ~70 ms per process start.
pkg_check_modules(FENESTRA_IMAGE_CODECS REQUIRED IMPORTED_TARGET libpng libjpeg stb)
target_link_libraries(fenestra_io PRIVATE PkgConfig::FENESTRA_IMAGE_CODECS)
# glTF 2.0 export of city models (gltf_writer.cpp): Debian ships tinygltf as a shared library.
find_package(TinyGLTF REQUIRED)
target_link_libraries(fenestra_io PRIVATE TinyGLTF::TinyGLTF)
# The CityGML module (libfenestra_citygml.so, opened by citygml_module.cpp with dlopen). It links
# the io and model static libraries, so those are compiled position independent; their symbols
# stay hidden inside the module (--exclude-libs), only fenestra_citygml_module() is exported.
set(FENESTRA_MODULE_DIR ${CMAKE_BINARY_DIR}/modules)
set_target_properties(fenestra_io fenestra_model PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(fenestra_citygml MODULE ${FENESTRA_CITYGML_MODULE_SOURCES})
target_link_libraries(fenestra_citygml PRIVATE fenestra_io fenestra_model fenestra_libcitygml)
# libxml2's streaming reader checks a CityGML file is well-formed before libcitygml parses it
# (citygml_model.cpp: libcitygml leaks what it built when xerces gives up on malformed XML).
find_package(LibXml2 REQUIRED)
target_link_libraries(fenestra_citygml PRIVATE LibXml2::LibXml2)
target_link_options(fenestra_citygml PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
set_target_properties(fenestra_citygml PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${FENESTRA_MODULE_DIR})
fenestra_target_warnings(fenestra_citygml)
target_compile_definitions(fenestra_io PRIVATE
  FENESTRA_CITYGML_MODULE_BUILD_PATH="${FENESTRA_MODULE_DIR}/libfenestra_citygml.so")
install(TARGETS fenestra_citygml LIBRARY DESTINATION bin)  # next to fenestra-cli (found via the executable)
# Executables that may read CityGML call this so the module is built with them (a link dependency
# would put libcitygml back into their start-up).
function(fenestra_uses_io_modules target)
  add_dependencies(${target} fenestra_citygml)
endfunction()
