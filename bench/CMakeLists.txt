# Benchmarks: each bench_*.cpp is one executable printing what it measured (Google Benchmark or
# its own table). They are never run by ctest; scripts/bench.sh runs them all.
find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE fenestra_algo fenestra_io fenestra_model benchmark::benchmark)
  # tests/scenes/: the buildings and labelled scans the tests and the benchmarks share.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    FENESTRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FENESTRA_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  fenestra_target_warnings(${name})
  fenestra_uses_io_modules(${name})
endforeach()
# The scan viewer benchmarks need the render layer (Embree, GL).
foreach(name bench_picking bench_points)
  if(TARGET ${name})
    target_link_libraries(${name} PRIVATE fenestra_render)
  endif()
endforeach()
# bench_studio renders the studio offscreen: it needs the app layer (and an X display to run).
if(TARGET bench_studio AND TARGET fenestra_studio)
  target_link_libraries(bench_studio PRIVATE fenestra_studio)
endif()
# bench_lidar_cgal runs CGAL's shape detection, whose plane fits need Eigen (CGAL_EIGEN3_ENABLED).
if(TARGET bench_lidar_cgal)
  find_package(Eigen3 REQUIRED NO_MODULE)
  target_link_libraries(bench_lidar_cgal PRIVATE CGAL::CGAL Eigen3::Eigen)
  target_compile_definitions(bench_lidar_cgal PRIVATE CGAL_EIGEN3_ENABLED)
endif()
# bench_startup times whole processes: the two front ends and its two baselines (an empty C++
# program; a decode-only process linking fenestra_io alone).
add_executable(startup_empty startup_empty.cpp)
add_executable(startup_decode startup_decode.cpp)
target_link_libraries(startup_decode PRIVATE fenestra_io fenestra_model)
if(TARGET bench_startup)
  target_link_libraries(bench_startup PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(bench_startup fenestra-cli fenestra startup_empty startup_decode)
  target_compile_definitions(bench_startup PRIVATE
    FENESTRA_CLI="$<TARGET_FILE:fenestra-cli>" FENESTRA_STUDIO="$<TARGET_FILE:fenestra>"
    FENESTRA_STARTUP_EMPTY="$<TARGET_FILE:startup_empty>" FENESTRA_STARTUP_DECODE="$<TARGET_FILE:startup_decode>")
endif()
