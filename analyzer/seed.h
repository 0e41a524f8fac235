// Seeds derived from seeds: one mixing function, so that every seeded stream (pose noise,
// scenes, trials) is drawn the same way.
#pragma once

#include <cstdint>

namespace graspscore {

// The splitmix64 finaliser: a bijection of 64-bit words whose outputs for nearby inputs are
// unrelated.
inline std::uint64_t MixSeed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace graspscore
