# A tiny project that uses an installed graspscore (tests/install/run.sh builds it): C++ only,
# as most users' projects are (find_package(graspscore) must not need the C language).
cmake_minimum_required(VERSION 3.22)
project(graspscore_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(graspscore 0.1 REQUIRED)
add_executable(downstream main.cc)
target_link_libraries(downstream PRIVATE graspscore::analyzer graspscore::validator)
install(TARGETS downstream RUNTIME DESTINATION bin)
message(STATUS "graspscore data: ${graspscore_DATA_DIR}")
