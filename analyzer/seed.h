// Seeds derived from seeds: one mixing function, so that every seeded stream (pose noise,
// scenes, trials) is drawn the same way.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace graspscore {

// Seeds are whole numbers in [0, kMaxSeed] (what a signed 64-bit integer holds, so that every
// language and file format that carries one carries it exactly).
inline constexpr std::uint64_t kMaxSeed = 9223372036854775807ULL;

// The seed `text` spells (decimal digits only, at most kMaxSeed); nullopt for anything else.
std::optional<std::uint64_t> ParseSeed(const std::string& text);

// What a seed must be, for messages: "a whole number in [0, 9223372036854775807]".
std::string SeedRangeText();

// The splitmix64 finaliser: a bijection of 64-bit words whose outputs for nearby inputs are
// unrelated.
inline std::uint64_t MixSeed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace graspscore
