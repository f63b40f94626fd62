// adrcsm simulator: numbers in messages.
#pragma once

#include <cstdarg>
#include <cstdio>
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

/// vprintf into a string (args is used up).
inline std::string vprintf_text(const char* format, va_list args) {
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  std::string out(static_cast<std::size_t>(n > 0 ? n : 0), '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, format, again);
  va_end(again);
  return out;
}

/// printf into a string.
[[gnu::format(printf, 1, 2)]] inline std::string printf_text(const char* format, ...) {
  va_list args;
  va_start(args, format);
  std::string out = vprintf_text(format, args);
  va_end(args);
  return out;
}

}  // namespace adrcsm::sim
