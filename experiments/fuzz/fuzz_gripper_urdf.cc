// Fuzzes the gripper URDF import (ImportGripperUrdf: urdfdom, the palm and two prismatic
// fingers, G's frame, the pads, the MJCF it writes) on a URDF file; inputs may reference the
// mesh file cube.stl next to it.
#include <console_bridge/console.h>

#include "experiments/fuzz/fuzz_util.h"
#include "mjcf/gripper_urdf.h"

using graspscore::fuzz::Accepts;
using graspscore::fuzz::CubeStl;
using graspscore::fuzz::WriteFile;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string cube = [] {
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);  // urdfdom's chatter
    return WriteFile("cube.stl", CubeStl());
  }();
  const std::string path = WriteFile("gripper.urdf", data, size);
  Accepts([&] { graspscore::ImportGripperUrdf(path); });
  return 0;
}
