# fenestra_algo: automatic splits, image processing, the LiDAR pipeline, fitting and sculpting.
# OpenCV, Eigen and CGAL stay inside .cpp files: public headers expose Fenestra's own types.
# CGAL translation units are named *_cgal.cpp and kept few (each costs ~90 s to compile).
file(GLOB_RECURSE ALGO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fenestra_algo STATIC ${ALGO_SOURCES})
target_link_libraries(fenestra_algo
  PUBLIC fenestra_model fenestra_io
  PRIVATE ${OpenCV_LIBS} Eigen3::Eigen Threads::Threads)
fenestra_target_warnings(fenestra_algo)
# CGAL (header-only; alpha shapes of the LiDAR pipeline) stays private: only *_cgal.cpp include it.
find_package(CGAL REQUIRED)
target_link_libraries(fenestra_algo PRIVATE CGAL::CGAL)
# Image codecs of fenestra_io's image_io.cpp (libpng, libjpeg-turbo, stb_image: they replace OpenCV's
# imgcodecs, whose GDAL and codec dependencies cost ~70 ms per process start). Set from here for
# now because src/io/CMakeLists.txt holds a neighbour's uncommitted edit; the same lines are there
# too and this block goes once that file is committed (linking twice is harmless).
pkg_check_modules(FENESTRA_IMAGE_CODECS_ALGO REQUIRED IMPORTED_TARGET libpng libjpeg stb)
target_link_libraries(fenestra_io PRIVATE PkgConfig::FENESTRA_IMAGE_CODECS_ALGO)
