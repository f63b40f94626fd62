// adrcsm: parameter checks that work with and without exceptions.
//
// Every parameter struct of the core has `ParamError validate() const noexcept`, which
// returns an empty error when all fields lie in their domains and otherwise names the
// first offending field, its value and the allowed range. Nothing here allocates except
// `to_string`, which hosted code uses to build a message.
#pragma once

#include <cmath>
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

  constexpr explicit operator bool() const noexcept { return name != nullptr; }
};

/// "BRL: a = -1 is outside the allowed range (0, inf)".
inline std::string to_string(const ParamError& e) {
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

namespace detail {

// Each check returns an empty error or one naming the field. NaN fails every check.
template <class T>
ParamError positive(const char* owner, const char* name, T v) noexcept {
  if (std::isfinite(v) && v > T(0)) return {};
  return {owner, name, static_cast<double>(v), "(0, inf)"};
}
template <class T>
ParamError positive_or_inf(const char* owner, const char* name, T v) noexcept {
  if (!std::isnan(v) && v > T(0)) return {};
  return {owner, name, static_cast<double>(v), "(0, inf]"};
}
template <class T>
ParamError non_negative(const char* owner, const char* name, T v) noexcept {
  if (std::isfinite(v) && v >= T(0)) return {};
  return {owner, name, static_cast<double>(v), "[0, inf)"};
}
template <class T>
ParamError open_unit(const char* owner, const char* name, T v) noexcept {
  if (std::isfinite(v) && v > T(0) && v < T(1)) return {};
  return {owner, name, static_cast<double>(v), "(0, 1)"};
}
template <class T>
ParamError finite(const char* owner, const char* name, T v) noexcept {
  if (std::isfinite(v)) return {};
  return {owner, name, static_cast<double>(v), "(-inf, inf), finite"};
}
template <class T>
ParamError nonzero(const char* owner, const char* name, T v) noexcept {
  if (std::isfinite(v) && v != T(0)) return {};
  return {owner, name, static_cast<double>(v), "finite and nonzero"};
}

/// The first non-empty error of a list, or an empty one.
template <class... E>
ParamError first_of(const E&... errors) noexcept {
  ParamError out{};
  ((out = out ? out : errors), ...);
  return out;
}

}  // namespace detail
}  // namespace adrcsm
