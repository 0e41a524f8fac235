// Fuzzes ReadMeshFile (assimp) on a file named by GRASPSCORE_FUZZ_MESH_EXT (".obj", ".stl"),
// and, for a mesh it reads, LoadObject with a mass (mass properties, resting pose).
#include "analyzer/object_io.h"
#include "experiments/fuzz/fuzz_util.h"

using graspscore::fuzz::Accepts;
using graspscore::fuzz::WriteFile;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      WriteFile(std::string("mesh") + GRASPSCORE_FUZZ_MESH_EXT, data, size);
  if (Accepts([&] { graspscore::ReadMeshFile(path); }))
    Accepts([&] { graspscore::LoadObject(path, 0.5); });
  return 0;
}
