// adrcsm: the CRL reaching law, its parameters and their descriptor (docs/maths.md).
#pragma once

#include <cmath>
#include <concepts>

#include "../law_base.hpp"

namespace adrcsm {

/// CRL, constant-rate reaching law: s' = -eps sgn(s).
template <std::floating_point T>
struct CrlParams {
  T epsilon{T(5)};  ///< gain [units of s per second], (0, inf)
  /// The first field outside its domain, or no error.
  [[nodiscard]] ParamError validate() const noexcept { return validate_fields(*this); }
};

/// The fields of CrlParams (names, units, allowed ranges) for the readers and writers.
template <std::floating_point T>
struct Describe<CrlParams<T>> : Names<"crl", "CRL", "constant-rate law s' = -eps sgn(s)"> {
  using P = CrlParams<T>;  ///< the described struct
  /// The fields, in the order validate() checks them.
  static constexpr auto kFields =
      std::tuple{number_field("epsilon", &P::epsilon, Domain::kPositive, "(unit of s)/s", "gain")};
};

/// CRL on LawBase: law(s) = -eps sgn(s).
template <std::floating_point T>
class Crl : public LawBase<T, CrlParams<T>> {
  using LawBase<T, CrlParams<T>>::p_;

 public:
  using LawBase<T, CrlParams<T>>::LawBase;

  /// s' = -eps sgn(s).
  [[nodiscard]] T operator()(T s) const noexcept { return -p_.epsilon * sgn(s); }
  /// t_r = |s0| / eps.
  [[nodiscard]] ReachingTime<T> reaching_time(T s0) const noexcept {
    return ReachingTime<T>::finite(std::abs(s0) / p_.epsilon);
  }
  /// Undisturbed, the Euler map's 2-cycle s, s - eps T sgn(s) is set by where s arrives.
  [[nodiscard]] EulerCycleNote<T> euler_cycle_note(T dt, T d) const noexcept {
    if (d != T(0)) return {};
    return {
        "CRL's 2-cycle depends on the phase at which s arrives: its band lies between eps T "
        "/ 2 = {low} and eps T = {high}; this s0 gives the value above",
        p_.epsilon * dt / T(2), p_.epsilon * dt};
  }
};

}  // namespace adrcsm
