// Fuzzes ReadObservationFile (graspscore.observation/1, the views.json `observe` writes and
// `analyze --cloud` reads beside the cloud).
#include "analyzer/com_estimate.h"
#include "experiments/fuzz/fuzz_util.h"

using graspscore::fuzz::Accepts;
using graspscore::fuzz::WriteFile;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = WriteFile("views.json", data, size);
  Accepts([&] { graspscore::ReadObservationFile(path); });
  return 0;
}
