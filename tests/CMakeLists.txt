# One GoogleTest executable per layer, so the model tests link without a display or CGAL.
find_package(GTest REQUIRED)
include(GoogleTest)

# Tests that read ../shared/data skip cleanly when it is absent (fresh clones, other machines).
set(FENESTRA_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real data for optional tests")

# Test code is thin glue around the libraries, which keep the build type's optimisation: the suites
# compile at -O1 in an optimised gcc build and at -O0 in the sanitized clang build, where most of a
# test file's cost is instrumenting gtest's and nlohmann-json's templates (one test file, measured on
# one core: gcc -O3 12.3 s, -O1 8.2 s; clang ASan -O1 16.3 s, -O0 7.2 s). CI builds the suites twice.
# In the sanitized build the test code is not instrumented at all: the code under test is, and the
# executables link the sanitizer runtimes, so every report from the libraries, the apps and the CLI
# still fails its test (test_city_model.cpp at -O0: 8.8 s with ASan + UBSan + coverage, 5.2 s
# without; 74 files). What is lost: a memory error in a test's own code, and the out-of-line copies
# of header templates that the linker takes from a test object instead of a library's.
function(fenestra_test_optimisation target)
  if(FENESTRA_SANITIZE)
    target_compile_options(${target} PRIVATE -O0 -fno-sanitize=all)
  elseif(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
    target_compile_options(${target} PRIVATE -O1)
  endif()
endfunction()

#   fenestra_test_suite(NAME FOLDER LIBS... [COST C])
# COST orders the first run of a fresh build dir (later runs use ctest's measured times): suites with
# the longest tests (the CLI's kill and city tests, the io suite's schema validations) start first.
function(fenestra_test_suite name folder)
  cmake_parse_arguments(PARSE_ARGV 2 SUITE "" "COST" "")
  if(NOT SUITE_COST)
    set(SUITE_COST 0)
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${SUITE_UNPARSED_ARGUMENTS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    FENESTRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FENESTRA_SHARED_DATA="${FENESTRA_SHARED_DATA}"
    FENESTRA_CLI="$<TARGET_FILE:fenestra-cli>")
  fenestra_target_warnings(${name})
  fenestra_test_optimisation(${name})
  fenestra_uses_io_modules(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 COST ${SUITE_COST})
endfunction()

fenestra_test_suite(fenestra_model_tests model fenestra_model)
fenestra_test_suite(fenestra_io_tests io fenestra_io COST 200)
fenestra_test_suite(fenestra_algo_tests algo fenestra_algo fenestra_io COST 100)
fenestra_test_suite(fenestra_cli_tests cli fenestra_model COST 300)
# Render and studio tests need OpenGL: each suite runs under its own Xvfb
# (tests/app/run_under_xvfb.sh), Mesa's llvmpipe rasterising, so results do not depend on a desktop.
#   fenestra_gl_test_suite(NAME FOLDER LIBS... [SEPARATE GTEST_FILTER...])
# Each SEPARATE filter is a ctest entry of its own, NAME[FILTER] (the studio kill test alone is half
# of the app suite), the rest of the suite is the entry NAME. The entries cost more than any other
# test (COST), so ctest starts them first instead of leaving one long GUI entry for the end of the
# run, alone on one core.
function(fenestra_gl_test_suite name folder)
  cmake_parse_arguments(PARSE_ARGV 2 GL "" "" "SEPARATE")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${GL_UNPARSED_ARGUMENTS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/render)
  target_compile_definitions(${name} PRIVATE
    FENESTRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FENESTRA_SHARED_DATA="${FENESTRA_SHARED_DATA}"
    FENESTRA_STUDIO="$<TARGET_FILE:fenestra>")
  fenestra_target_warnings(${name})
  fenestra_test_optimisation(${name})
  fenestra_uses_io_modules(${name})
  set(runner ${CMAKE_CURRENT_SOURCE_DIR}/app/run_under_xvfb.sh)
  set(entries "")
  set(rest "")
  foreach(filter ${GL_SEPARATE})
    add_test(NAME ${name}[${filter}] COMMAND ${runner} $<TARGET_FILE:${name}> --gtest_filter=${filter})
    list(APPEND entries ${name}[${filter}])
    string(APPEND rest ":${filter}")
  endforeach()
  if(rest)
    string(SUBSTRING "${rest}" 1 -1 rest)
    add_test(NAME ${name} COMMAND ${runner} $<TARGET_FILE:${name}> --gtest_filter=-${rest})
  else()
    add_test(NAME ${name} COMMAND ${runner} $<TARGET_FILE:${name}>)
  endif()
  list(APPEND entries ${name})
  # ~40 s for each app entry in the Release build on the loaded 2-core machine; ASan + UBSan runs
  # every process (the studio is started ~40 times) several times slower.
  if(FENESTRA_SANITIZE)
    set_tests_properties(${entries} PROPERTIES TIMEOUT 1200 COST 10000)
  else()
    set_tests_properties(${entries} PROPERTIES TIMEOUT 240 COST 10000)
  endif()
endfunction()
# (The scan viewer's Embree tests live in tests/render too and run in the same suite.)
fenestra_gl_test_suite(fenestra_render_tests render fenestra_render fenestra_io)
fenestra_gl_test_suite(fenestra_app_tests app fenestra_studio SEPARATE "KillSafety.*")
if(TARGET fenestra_app_tests)
  add_dependencies(fenestra_app_tests fenestra)
endif()

if(TARGET fenestra-cli AND TARGET fenestra_cli_tests)
  add_dependencies(fenestra_cli_tests fenestra-cli)
endif()
