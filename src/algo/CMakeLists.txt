# fenestra_algo: automatic splits, image processing, the LiDAR pipeline, fitting and sculpting.
# Eigen and CGAL stay inside .cpp files: public headers expose Fenestra's own types. The image
# operations are our own (photo/image_filters.h): OpenCV cost every process ~7 ms of start-up.
# CGAL translation units are named *_cgal.cpp and kept few (each costs ~90 s to compile).
file(GLOB_RECURSE ALGO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fenestra_algo STATIC ${ALGO_SOURCES})
target_link_libraries(fenestra_algo
  PUBLIC fenestra_model fenestra_io
  PRIVATE Eigen3::Eigen Threads::Threads)
fenestra_target_warnings(fenestra_algo)
# CGAL (header-only; alpha shapes of the LiDAR pipeline) stays private: only *_cgal.cpp include it.
find_package(CGAL REQUIRED)
target_link_libraries(fenestra_algo PRIVATE CGAL::CGAL)
