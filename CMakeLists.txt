cmake_minimum_required(VERSION 3.25)
project(Fenestra VERSION 0.1.0 LANGUAGES CXX C)

# Layers (see docs/ARCHITECTURE.md and ../shared/STYLE.md):
#   fenestra_model  <- std + header-only libs (GLM, nlohmann-json)
#   fenestra_algo   <- model + Eigen, CGAL (CGAL only in a few isolated .cpp files)
#   fenestra_render <- model + algo + OpenGL, Embree
#   fenestra (app)  <- everything, GLFW + Dear ImGui
#   fenestra-cli    <- model + algo only
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FENESTRA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FENESTRA_BUILD_BENCH "Build the benchmarks under bench/" ON)

option(FENESTRA_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer (own build dir)" OFF)
option(FENESTRA_FUZZ "Build the libFuzzer targets fuzz_<format> under fuzz/ (clang; implies FENESTRA_SANITIZE)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FenestraWarnings)
include(FenestraSanitize)

find_package(PkgConfig REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(glm REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(src/model)
add_subdirectory(src/io)
add_subdirectory(src/algo)
# The render layer and the studio (issue 3).
add_subdirectory(src/render)
add_subdirectory(src/app)
add_subdirectory(src/cli)

if(FENESTRA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FENESTRA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FENESTRA_FUZZ)
  add_subdirectory(fuzz)
endif()
fenestra_sanitize_fixups()
