// adrcsm: the DHRL reaching law, its parameters and their descriptor (docs/maths.md).
#pragma once

#include <cmath>
#include <concepts>

#include "../law_base.hpp"

namespace adrcsm {

/// Which reading of the paper's DHRL eq. 11 to use.
enum class DhrlForm {
  kSinh,   ///< s' = -k1 tanh(a s) - k2 sinh(b s)    (reading: the default)
  kSCosh,  ///< s' = -k1 tanh(a s) - k2 s cosh(b s)  (the extracted text, literally)
};

/// DHRL, double hyperbolic reaching law. Near 0 it is linear (slope k1 a + k2 b, or
/// k1 a + k2 for kSCosh), so s reaches 0 only asymptotically.
template <std::floating_point T>
struct DhrlParams {
  T k1{T(5)};                      ///< tanh gain [units of s per second], (0, inf)
  T k2{T(0.5)};                    ///< hyperbolic gain [units of s per second], (0, inf)
  T a{T(1)};                       ///< tanh slope [1/(units of s)], (0, inf)
  T b{T(1)};                       ///< sinh/cosh slope [1/(units of s)], (0, inf)
  DhrlForm form{DhrlForm::kSinh};  ///< the k2 term: sinh(b s), or s cosh(b s)
  /// The first field outside its domain, or no error.
  [[nodiscard]] ParamError validate() const noexcept { return validate_fields(*this); }
};

/// The fields of DhrlParams (names, units, allowed ranges) for the readers and writers.
template <std::floating_point T>
struct Describe<DhrlParams<T>>
    : Names<"dhrl", "DHRL", "double hyperbolic law s' = -k1 tanh(a s) - k2 sinh(b s)"> {
  using P = DhrlParams<T>;  ///< the described struct
  /// The fields, in the order validate() checks them.
  static constexpr auto kFields = std::tuple{
      number_field("k1", &P::k1, Domain::kPositive, "(unit of s)/s", "tanh gain"),
      number_field("k2", &P::k2, Domain::kPositive, "(unit of s)/s", "hyperbolic gain"),
      number_field("a", &P::a, Domain::kPositive, "1/(unit of s)", "tanh slope"),
      number_field("b", &P::b, Domain::kPositive, "1/(unit of s)", "sinh (or cosh) slope"),
      choice_field("form", &P::form, {{"sinh", DhrlForm::kSinh}, {"s-cosh", DhrlForm::kSCosh}},
                   "k2 term: sinh(b s), or s cosh(b s) as the extracted text reads")};
};

/// DHRL on LawBase: law(s) = -k1 tanh(a s) - k2 h(s), h = sinh(b s) or s cosh(b s) (DhrlForm).
template <std::floating_point T>
class Dhrl : public LawBase<T, DhrlParams<T>> {
  using LawBase<T, DhrlParams<T>>::p_;

 public:
  using LawBase<T, DhrlParams<T>>::LawBase;

  /// s' = -k1 tanh(a s) - k2 sinh(b s), or -k1 tanh(a s) - k2 s cosh(b s) (kSCosh).
  [[nodiscard]] T operator()(T s) const noexcept {
    const T hyper = p_.form == DhrlForm::kSinh ? std::sinh(p_.b * s) : s * std::cosh(p_.b * s);
    return -p_.k1 * std::tanh(p_.a * s) - p_.k2 * hyper;
  }
  /// 0 from s0 = 0; from any other s0 asymptotic (the law is linear near 0).
  [[nodiscard]] ReachingTime<T> reaching_time(T s0) const noexcept {
    if (s0 == T(0)) return ReachingTime<T>::finite(T(0));
    return ReachingTime<T>::asymptotic();
  }
};

}  // namespace adrcsm
