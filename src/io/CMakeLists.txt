# fenestra_io: point-cloud and mesh file formats (PLY, XYZ/TXT/PTS/CSV, LAS, PCD, OBJ, OFF,
# CityGML, CityJSON). Depends on the model's data types; no GL, no OpenCV.
find_package(tinyobjloader REQUIRED)
find_package(citygml REQUIRED)
file(GLOB_RECURSE IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fenestra_io STATIC ${IO_SOURCES})
target_link_libraries(fenestra_io PUBLIC fenestra_model PRIVATE tinyobjloader::tinyobjloader citygml::citygml)
fenestra_target_warnings(fenestra_io)
