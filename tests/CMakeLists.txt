# One GoogleTest executable per layer, so the model tests link without a display or OpenCV.
find_package(GTest REQUIRED)
include(GoogleTest)

# Tests that read ../shared/data skip cleanly when it is absent (fresh clones, other machines).
set(FENESTRA_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real data for optional tests")

function(fenestra_test_suite name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    FENESTRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FENESTRA_SHARED_DATA="${FENESTRA_SHARED_DATA}"
    FENESTRA_CLI="$<TARGET_FILE:fenestra-cli>")
  fenestra_target_warnings(${name})
  fenestra_uses_io_modules(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

fenestra_test_suite(fenestra_model_tests model fenestra_model)
fenestra_test_suite(fenestra_io_tests io fenestra_io)
fenestra_test_suite(fenestra_algo_tests algo fenestra_algo fenestra_io)
fenestra_test_suite(fenestra_cli_tests cli fenestra_model)
# Render and studio tests need OpenGL: each suite runs as ONE ctest entry under its own Xvfb
# (tests/app/run_under_xvfb.sh), Mesa's llvmpipe rasterising, so results do not depend on a desktop.
function(fenestra_gl_test_suite name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/render)
  target_compile_definitions(${name} PRIVATE
    FENESTRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FENESTRA_SHARED_DATA="${FENESTRA_SHARED_DATA}"
    FENESTRA_STUDIO="$<TARGET_FILE:fenestra>")
  fenestra_target_warnings(${name})
  fenestra_uses_io_modules(${name})
  add_test(NAME ${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/run_under_xvfb.sh $<TARGET_FILE:${name}>)
  # ~80 s for the app suite in the Release build on the loaded 2-core machine; ASan + UBSan runs
  # every process (the studio is started ~40 times) several times slower.
  if(FENESTRA_SANITIZE)
    set_tests_properties(${name} PROPERTIES TIMEOUT 1200)
  else()
    set_tests_properties(${name} PROPERTIES TIMEOUT 240)
  endif()
endfunction()
# (The scan viewer's Embree tests live in tests/render too and run in the same suite.)
fenestra_gl_test_suite(fenestra_render_tests render fenestra_render fenestra_io)
fenestra_gl_test_suite(fenestra_app_tests app fenestra_studio)
if(TARGET fenestra_app_tests)
  add_dependencies(fenestra_app_tests fenestra)
endif()

if(TARGET fenestra-cli AND TARGET fenestra_cli_tests)
  add_dependencies(fenestra_cli_tests fenestra-cli)
endif()
