// adrcsm simulator: numbers in messages.
#pragma once

#include <sstream>
#include <string>

namespace adrcsm::sim {

/// v with 6 significant digits, as messages show times and gains ("0.0035", "1e+08").
inline std::string six_digits(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

}  // namespace adrcsm::sim
