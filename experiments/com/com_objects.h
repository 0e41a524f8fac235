// Generated training objects for the learned CoM estimator (issue 15): compositions of
// primitives and convex prism meshes with random, non-uniform densities. None of them is a built-in or a YCB object:
// those are the held-out set.
#pragma once

#include <cstdint>
#include <string>

#include "analyzer/object.h"

namespace graspscore {

// The families the generator draws from, in turn by index.
enum class ComObjectFamily {
  kSingle,       // one box, cylinder, capsule, sphere or prism mesh, uniform
  kTool,         // a long handle (wood, plastic) with a compact head (metal) at one end
  kComposition,  // 2–5 primitives, each touching the one before, each of its own density
  kFlat,         // a disc or plate with a handle out of its rim, level or raised
  kFilled,       // a thin-walled box, or a can or bottle, partly filled with contents of another density
  kBar,          // a long bar or board, with up to three small parts of other densities on it
};
inline constexpr int kComObjectFamilies = 6;

const char* ComObjectFamilyName(ComObjectFamily f);

// Object `index` of the generator with `seed`: family index % kComObjectFamilies, sizes and
// densities drawn from MixSeed(seed, index); mass 0.1–2 kg (scaling every density alike, so the
// CoM is the densities'); resting pose the default one (the scene settles it).
ObjectModel GenerateComObject(std::uint64_t seed, int index);

}  // namespace graspscore
