// adrcsm: the ERL reaching law, its parameters and their descriptor (docs/maths.md).
#pragma once

#include <cmath>
#include <concepts>

#include "../law_base.hpp"

namespace adrcsm {

/// ERL, exponential reaching law (Fallaha et al., IEEE TIE 58(2), 2011):
/// s' = -eps sgn(s) / D(s), D(s) = alpha + (1 - alpha) exp(-beta |s|^p).
/// Far from the surface D -> alpha (rate eps/alpha); at the surface D = 1 (rate eps).
/// Reading: the extracted eq. 6 of the paper also seems to carry |s|^alpha; its own
/// reaching-time eq. 8 fits this form, which is the one implemented.
template <std::floating_point T>
struct ErlParams {
  T epsilon{T(5)};  ///< gain [units of s per second], (0, inf)
  T alpha{T(0.5)};  ///< floor of D, (0, 1)
  T beta{T(2)};     ///< decay rate [(units of s)^-p], (0, inf)
  T p{T(1)};        ///< exponent of |s|, (0, inf)
  /// The first field outside its domain, or no error.
  [[nodiscard]] ParamError validate() const noexcept { return validate_fields(*this); }
};

/// The fields of ErlParams (names, units, allowed ranges) for the readers and writers.
template <std::floating_point T>
struct Describe<ErlParams<T>>
    : Names<"erl", "ERL",
            "exponential law s' = -eps sgn(s) / (alpha + (1 - alpha) exp(-beta |s|^p))"> {
  using P = ErlParams<T>;  ///< the described struct
  /// The fields, in the order validate() checks them.
  static constexpr auto kFields = std::tuple{
      number_field("epsilon", &P::epsilon, Domain::kPositive, "(unit of s)/s", "gain"),
      number_field("alpha", &P::alpha, Domain::kOpenUnit, "", "floor of the denominator"),
      number_field("beta", &P::beta, Domain::kPositive, "(unit of s)^-p", "decay rate"),
      number_field("p", &P::p, Domain::kPositive, "", "exponent of |s|")};
};

/// ERL on LawBase: law(s) = -eps sgn(s) / D(s).
template <std::floating_point T>
class Erl : public LawBase<T, ErlParams<T>> {
  using LawBase<T, ErlParams<T>>::p_;

 public:
  using LawBase<T, ErlParams<T>>::LawBase;

  /// D(s) = alpha + (1 - alpha) exp(-beta |s|^p): 1 at s = 0, down to alpha far from it.
  [[nodiscard]] T denominator(T s) const noexcept {
    return p_.alpha + (T(1) - p_.alpha) * std::exp(-p_.beta * std::pow(std::abs(s), p_.p));
  }
  /// s' = -eps sgn(s) / D(s).
  [[nodiscard]] T operator()(T s) const noexcept { return -p_.epsilon * sgn(s) / denominator(s); }
  /// t_r = int_0^|s0| D(s) ds / eps; closed form for p = 1:
  /// (alpha |s0| + (1 - alpha)(1 - exp(-beta |s0|)) / beta) / eps.
  [[nodiscard]] ReachingTime<T> reaching_time(T s0) const noexcept {
    const T m = std::abs(s0);
    if (m == T(0)) return ReachingTime<T>::finite(T(0));
    if (p_.p != T(1)) return ReachingTime<T>::no_closed_form();
    const T t =
        (p_.alpha * m + (T(1) - p_.alpha) * -std::expm1(-p_.beta * m) / p_.beta) / p_.epsilon;
    return ReachingTime<T>::finite(t);
  }
};

}  // namespace adrcsm
