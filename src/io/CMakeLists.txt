# fenestra_io: point-cloud and mesh file formats (PLY, XYZ/TXT/PTS/CSV, LAS, PCD, OBJ, OFF,
# CityGML, CityJSON). Depends on the model's data types; no GL, no OpenCV.
find_package(tinyobjloader REQUIRED)
# The _double build of the same library: OBJ exports of georeferenced models (UTM, ~10^6 m) lose
# centimetres in float.
# libcitygml's CMake config lists libgdal.so, libGLU.so and libxerces-c.so for linking, which would
# drag in libgdal-dev and friends although libcitygml.so already records those as its own runtime
# dependencies. We link the library alone.
find_library(FENESTRA_CITYGML_LIBRARY NAMES citygml REQUIRED)
find_path(FENESTRA_CITYGML_INCLUDE_DIR citygml/citygml.h PATH_SUFFIXES citygml REQUIRED)
add_library(fenestra_citygml INTERFACE)
target_link_libraries(fenestra_citygml INTERFACE ${FENESTRA_CITYGML_LIBRARY})
target_include_directories(fenestra_citygml SYSTEM INTERFACE ${FENESTRA_CITYGML_INCLUDE_DIR})
file(GLOB_RECURSE IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fenestra_io STATIC ${IO_SOURCES})
target_link_libraries(fenestra_io PUBLIC fenestra_model PRIVATE tinyobjloader::tinyobjloader_double fenestra_citygml)
fenestra_target_warnings(fenestra_io)
