#pragma once
// Numbers in messages: `significant` significant digits, shortest form (std::ostream defaults).
#include <sstream>
#include <string>

namespace lvsim {

inline std::string formatNumber(double v, int significant) {
  std::ostringstream os;
  os.precision(significant);
  os << v;
  return os.str();
}

}  // namespace lvsim
