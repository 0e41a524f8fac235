#include "mjcf/internal/mjcf_text.h"

#include <cctype>
#include <locale>
#include <sstream>

namespace graspscore {

std::string Num(double v) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(17);
  s << v;
  return s.str();
}

std::string Nums(std::initializer_list<double> vs) {
  std::string s;
  for (double v : vs) s += (s.empty() ? "" : " ") + Num(v);
  return s;
}

std::string SafeName(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out.substr(0, 40);
}

}  // namespace graspscore
