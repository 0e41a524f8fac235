#include "analyzer/seed.h"

namespace graspscore {

std::optional<std::uint64_t> ParseSeed(const std::string& text) {
  const bool digits = !text.empty() && text.size() <= 19 && text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits) return std::nullopt;
  const std::uint64_t value = std::stoull(text);  // 19 digits fit in 64 bits
  if (value > kMaxSeed) return std::nullopt;
  return value;
}

std::string SeedRangeText() { return "a whole number in [0, " + std::to_string(kMaxSeed) + "]"; }

}  // namespace graspscore
