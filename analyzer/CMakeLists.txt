find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)
file(GLOB analyzer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
graspscore_library(analyzer
  SOURCES ${analyzer_sources}
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE_DEPS assimp::assimp HDF5::HDF5 ZLIB::ZLIB)
# Where an installed graspscore finds its data when nothing else says (analyzer/gripper.h, DataDir).
target_compile_definitions(graspscore_analyzer PRIVATE
  GRASPSCORE_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/graspscore")
