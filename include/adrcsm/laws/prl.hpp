// adrcsm: the PRL reaching law, its parameters and their descriptor (docs/maths.md).
#pragma once

#include <cmath>
#include <concepts>

#include "../law_base.hpp"

namespace adrcsm {

/// PRL, power-rate reaching law: s' = -eps |s|^alpha sgn(s).
template <std::floating_point T>
struct PrlParams {
  T epsilon{T(5)};  ///< gain [(units of s)^(1-alpha) per second], (0, inf)
  T alpha{T(0.5)};  ///< power, (0, 1)
  /// The first field outside its domain, or no error.
  [[nodiscard]] ParamError validate() const noexcept { return validate_fields(*this); }
};

/// The fields of PrlParams (names, units, allowed ranges) for the readers and writers.
template <std::floating_point T>
struct Describe<PrlParams<T>> : Names<"prl", "PRL", "power-rate law s' = -eps |s|^alpha sgn(s)"> {
  using P = PrlParams<T>;  ///< the described struct
  /// The fields, in the order validate() checks them.
  static constexpr auto kFields = std::tuple{
      number_field("epsilon", &P::epsilon, Domain::kPositive, "(unit of s)^(1-alpha)/s", "gain"),
      number_field("alpha", &P::alpha, Domain::kOpenUnit, "", "power of |s|")};
};

/// PRL on LawBase: law(s) = -eps |s|^alpha sgn(s).
template <std::floating_point T>
class Prl : public LawBase<T, PrlParams<T>> {
  using LawBase<T, PrlParams<T>>::p_;

 public:
  using LawBase<T, PrlParams<T>>::LawBase;

  /// s' = -eps |s|^alpha sgn(s).
  [[nodiscard]] T operator()(T s) const noexcept {
    return -p_.epsilon * std::pow(std::abs(s), p_.alpha) * sgn(s);
  }
  /// t_r = |s0|^(1 - alpha) / (eps (1 - alpha)).
  [[nodiscard]] ReachingTime<T> reaching_time(T s0) const noexcept {
    const T q = T(1) - p_.alpha;
    return ReachingTime<T>::finite(std::pow(std::abs(s0), q) / (p_.epsilon * q));
  }
};

}  // namespace adrcsm
