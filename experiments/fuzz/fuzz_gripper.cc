// Fuzzes ReadGripperSpec (graspscore.gripper/1) and ApplyLimits (graspscore.limits/1) on the
// shipped Fetch spec with the same input.
#include "analyzer/gripper.h"
#include "experiments/fuzz/fuzz_util.h"

using graspscore::fuzz::Accepts;
using graspscore::fuzz::WriteFile;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const graspscore::GripperSpec fetch = graspscore::DefaultGripperSpec();
  const std::string path = WriteFile("gripper.json", data, size);
  Accepts([&] { graspscore::ReadGripperSpec(path); });
  graspscore::GripperSpec spec = fetch;
  Accepts([&] { graspscore::ApplyLimits(path, spec); });
  return 0;
}
