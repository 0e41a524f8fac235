cmake_minimum_required(VERSION 3.22)
project(graspscore VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRASPSCORE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRASPSCORE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(GRASPSCORE_WERROR "Treat compiler warnings as errors (on in CI)" OFF)

include(cmake/graspscore.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(assimp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Absolute path of the source tree: built-in data (objects, gripper MJCF) are found from it
# unless GRASPSCORE_DATA_DIR is set at run time.
set(GRASPSCORE_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(analyzer)
add_subdirectory(mjcf)
add_subdirectory(validator)
add_subdirectory(renders)
add_subdirectory(pipeline)
add_subdirectory(experiments/calibration)
add_subdirectory(cli)
if(GRASPSCORE_BUILD_BENCHMARKS)
  add_subdirectory(experiments)
endif()
if(GRASPSCORE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
