// adrcsm: Gao's discrete reaching law, its parameters and their descriptor (docs/maths.md).
#pragma once

#include <cmath>
#include <concepts>

#include "../law_base.hpp"

namespace adrcsm {

/// Gao's discrete reaching law (Gao, Wang and Homaifa, IEEE TIE 42(2), 1995):
/// s[k+1] = (1 - q T) s[k] - eps T sgn(s[k]), which is s' = -q s - eps sgn(s) held over
/// one sample T. It asks 1 - q T > 0; its quasi-sliding band is eps T / (2 - q T)
/// (docs/maths.md, "Sampled reaching laws").
template <std::floating_point T>
struct GaoParams {
  T epsilon{T(5)};  ///< switching gain [units of s per second], (0, inf)
  T q{T(10)};       ///< exponential rate [1/s], (0, inf); the sample time must satisfy q T < 1
  /// The first field outside its domain, or no error.
  [[nodiscard]] ParamError validate() const noexcept { return validate_fields(*this); }
};

/// The fields of GaoParams (names, units, allowed ranges) for the readers and writers.
template <std::floating_point T>
struct Describe<GaoParams<T>>
    : Names<
          "gao", "Gao",
          "Gao's discrete law s[k+1] = (1 - q T) s[k] - eps T sgn(s[k]): s' = -q s - eps sgn(s)"> {
  using P = GaoParams<T>;  ///< the described struct
  /// The fields, in the order validate() checks them.
  static constexpr auto kFields = std::tuple{
      number_field("epsilon", &P::epsilon, Domain::kPositive, "(unit of s)/s", "switching gain"),
      number_field("q", &P::q, Domain::kPositive, "1/s",
                   "exponential rate; 1 - q T > 0 at sample time T")};
};

/// Gao's law on LawBase: law(s) = -q s - eps sgn(s), with the sample-time condition q T < 1.
template <std::floating_point T>
class Gao : public LawBase<T, GaoParams<T>> {
  using LawBase<T, GaoParams<T>>::p_;

 public:
  using LawBase<T, GaoParams<T>>::LawBase;

  /// s' = -q s - eps sgn(s).
  [[nodiscard]] T operator()(T s) const noexcept { return -p_.q * s - p_.epsilon * sgn(s); }
  /// t_r = ln(1 + q |s0| / eps) / q, the continuous law's time.
  [[nodiscard]] ReachingTime<T> reaching_time(T s0) const noexcept {
    return ReachingTime<T>::finite(std::log1p(p_.q * std::abs(s0) / p_.epsilon) / p_.q);
  }
  /// The discrete law s[k+1] = (1 - q T) s[k] - eps T sgn(s[k]) is meant for q T < 1.
  [[nodiscard]] SampleTimeCondition<T> sample_time_condition(T dt) const noexcept {
    return {p_.q * dt, "q", "Gao's law needs 1 - q T > 0"};
  }
  /// At any T and d: samples_to_band counts to the first sample inside the band, and the
  /// orbit approaches the cycle by a factor (1 - q T)^2 every two samples.
  [[nodiscard]] EulerCycleNote<T> euler_cycle_note(T, T) const noexcept {
    return {
        "samples_to_band is the first sample inside the band; the orbit approaches the cycle "
        "by a factor (1 - q T)^2 every two samples"};
  }
};

}  // namespace adrcsm
