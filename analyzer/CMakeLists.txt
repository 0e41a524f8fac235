file(GLOB analyzer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
graspscore_library(analyzer
  SOURCES ${analyzer_sources}
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE_DEPS assimp::assimp)
