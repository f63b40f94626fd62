// adrcsm: the SPRL reaching law, its parameters and their descriptor (docs/maths.md).
#pragma once

#include <cmath>
#include <concepts>

#include "../law_base.hpp"

namespace adrcsm {

/// SPRL, saturated power-rate law: s' = -eps fal(s, alpha, delta). Linear inside
/// |s| <= delta, so s decays exponentially there and never reaches 0 in finite time.
template <std::floating_point T>
struct SprlParams {
  T epsilon{T(5)};  ///< gain, (0, inf)
  T alpha{T(0.5)};  ///< power outside the linear band, (0, 1)
  T delta{T(0.5)};  ///< half-width of the linear band [units of s], (0, inf)
  /// The first field outside its domain, or no error.
  [[nodiscard]] ParamError validate() const noexcept { return validate_fields(*this); }
};

/// The fields of SprlParams (names, units, allowed ranges) for the readers and writers.
template <std::floating_point T>
struct Describe<SprlParams<T>>
    : Names<"sprl", "SPRL", "saturated power-rate law s' = -eps fal(s, alpha, delta)"> {
  using P = SprlParams<T>;  ///< the described struct
  /// The fields, in the order validate() checks them.
  static constexpr auto kFields = std::tuple{
      number_field("epsilon", &P::epsilon, Domain::kPositive, "(unit of s)^(1-alpha)/s", "gain"),
      number_field("alpha", &P::alpha, Domain::kOpenUnit, "", "power outside the linear band"),
      number_field("delta", &P::delta, Domain::kPositive, "unit of s",
                   "half-width of the linear band")};
};

/// SPRL on LawBase: law(s) = -eps fal(s, alpha, delta).
template <std::floating_point T>
class Sprl : public LawBase<T, SprlParams<T>> {
  using LawBase<T, SprlParams<T>>::p_;

 public:
  using LawBase<T, SprlParams<T>>::LawBase;

  /// s' = -eps fal(s, alpha, delta).
  [[nodiscard]] T operator()(T s) const noexcept {
    return -p_.epsilon * fal(s, p_.alpha, p_.delta);
  }
  /// 0 from s0 = 0; from any other s0 asymptotic (the law is linear in |s| <= delta).
  [[nodiscard]] ReachingTime<T> reaching_time(T s0) const noexcept {
    if (s0 == T(0)) return ReachingTime<T>::finite(T(0));
    return ReachingTime<T>::asymptotic();
  }
};

}  // namespace adrcsm
