find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)
# HACD (convex decomposition) from libbullet-extras-dev: headers under bullet/, no CMake package.
find_path(HACD_INCLUDE_DIR HACD/hacdHACD.h PATH_SUFFIXES bullet REQUIRED)
find_library(HACD_LIBRARY HACD REQUIRED)
# GLPK (the grasp statics' linear programmes, analyzer/statics.h) from libglpk-dev: no CMake package.
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
# qhull (convex hulls, ConvexHull) from libqhull-dev: its reentrant C library.
find_library(QHULL_R_LIBRARY qhull_r REQUIRED)
file(GLOB analyzer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
graspscore_library(analyzer
  SOURCES ${analyzer_sources}
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE_DEPS assimp::assimp HDF5::HDF5 ZLIB::ZLIB ${HACD_LIBRARY} ${GLPK_LIBRARY} ${QHULL_R_LIBRARY})
target_include_directories(graspscore_analyzer SYSTEM PRIVATE ${HACD_INCLUDE_DIR} ${GLPK_INCLUDE_DIR})
# Where an installed graspscore finds its data when nothing else says (analyzer/gripper.h, DataDir).
target_compile_definitions(graspscore_analyzer PRIVATE
  GRASPSCORE_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/graspscore")
