// adrcsm: parameter checks that work with and without exceptions.
//
// Every parameter struct of the core has `ParamError validate() const noexcept`, which
// returns an empty error when all fields lie in their domains and otherwise names the
// first offending field, its value and the allowed range. Nothing here allocates except
// `to_string`, which hosted code uses to build a message.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#if defined(__cpp_exceptions)
#include <stdexcept>
#endif

namespace adrcsm {

/// A parameter outside its domain: which object, which field, its value, what is allowed.
/// Empty (evaluates to false) when there is no error.
struct ParamError {
  const char* owner = nullptr;    ///< e.g. "BRL"
  const char* name = nullptr;     ///< e.g. "a"
  double value = 0.0;             ///< the rejected value
  const char* allowed = nullptr;  ///< e.g. "(0, inf)"

  /// Whether there is an error (a field is named).
  constexpr explicit operator bool() const noexcept { return name != nullptr; }
};

/// "BRL: a = -1 is outside the allowed range (0, inf)".
[[nodiscard]] inline std::string to_string(const ParamError& e) {
  if (!e) return "no error";
  char value[64];
  std::snprintf(value, sizeof value, "%.17g", e.value);
  return std::string(e.owner) + ": " + e.name + " = " + value + " is outside the allowed range " +
         e.allowed;
}

/// Hosted code: throw std::invalid_argument carrying to_string(e). Builds without
/// exceptions abort instead; such code calls validate() first and never gets here.
inline void enforce(const ParamError& e) {
  if (!e) return;
#if defined(__cpp_exceptions)
  throw std::invalid_argument(to_string(e));
#else
  std::abort();
#endif
}

}  // namespace adrcsm
