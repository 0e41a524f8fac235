// Writing MJCF text: numbers in the C locale at full precision and names that need no
// escaping. Internal to mjcf/ (mjcf/internal/ is not installed).
#pragma once

#include <initializer_list>
#include <string>

namespace graspscore {

// v in the C locale with 17 significant digits.
std::string Num(double v);

// Space-separated Num of each value.
std::string Nums(std::initializer_list<double> vs);

// Letters, digits and '_' only (others become '_'), at most 40 characters, so that names need
// no XML escaping.
std::string SafeName(const std::string& s);

}  // namespace graspscore
