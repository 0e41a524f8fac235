// Fuzzes LoadUrdfObject (urdfdom) on a URDF file; inputs may reference the mesh file cube.stl
// next to it.
#include <console_bridge/console.h>

#include "experiments/fuzz/fuzz_util.h"
#include "mjcf/urdf.h"

using graspscore::fuzz::Accepts;
using graspscore::fuzz::CheckObject;
using graspscore::fuzz::CubeStl;
using graspscore::fuzz::WriteFile;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string cube = [] {
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);  // urdfdom's chatter
    return WriteFile("cube.stl", CubeStl());
  }();
  const std::string path = WriteFile("object.urdf", data, size);
  Accepts([&] { CheckObject(graspscore::LoadUrdfObject(path, std::nullopt)); });
  return 0;
}
