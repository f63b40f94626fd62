// adrcsm: the BRL reaching law, its parameters and their descriptor (docs/maths.md).
#pragma once

#include <cmath>
#include <concepts>
#include <numbers>

#include "../law_base.hpp"

namespace adrcsm {

/// B(s), the brachistochrone function, odd in s. For 0 <= s < 2a, on the cycloid
/// s = a (1 + cos u), B = a (sin u - u + pi); with v = pi - u = 2 asin(sqrt(s / 2a)),
/// \f[ B(s) = \sqrt{s\,(2a - s)} + 2a \arcsin\sqrt{s / 2a}, \qquad 0 \le s < 2a, \f]
/// the form evaluated here (no cancellation near s = 0), and \f$B(s) = \frac{\pi}{2} s\f$ for
/// s >= 2a. B is continuous at 2a (value pi a) with slope tan(u/2): 0 from the left, pi/2 from
/// the right. Near 0, B ~ 2 sqrt(2 a |s|): an infinite slope, like PRL with alpha = 1/2.
template <std::floating_point T>
[[nodiscard]] T brachistochrone(T s, T a) noexcept {
  const T m = std::abs(s);
  const T two_a = T(2) * a;
  T b;
  if (m >= two_a) {
    b = std::numbers::pi_v<T> / T(2) * m;
  } else {
    b = std::sqrt(m * (two_a - m)) + two_a * std::asin(std::sqrt(m / two_a));
  }
  return b * sgn(s);
}

/// BRL, brachistochrone reaching law: s' = -eps B(s).
template <std::floating_point T>
struct BrlParams {
  T epsilon{T(5)};  ///< gain [1/s], (0, inf)
  T a{T(0.5)};      ///< cycloid radius: the branch spans |s| < 2a [units of s], (0, inf)
  /// The first field outside its domain, or no error.
  [[nodiscard]] ParamError validate() const noexcept { return validate_fields(*this); }
};

/// The fields of BrlParams (names, units, allowed ranges) for the readers and writers.
template <std::floating_point T>
struct Describe<BrlParams<T>> : Names<"brl", "BRL", "brachistochrone law s' = -eps B(s)"> {
  using P = BrlParams<T>;  ///< the described struct
  /// The fields, in the order validate() checks them.
  static constexpr auto kFields =
      std::tuple{number_field("epsilon", &P::epsilon, Domain::kPositive, "1/s", "gain"),
                 number_field("a", &P::a, Domain::kPositive, "unit of s",
                              "cycloid radius: the branch spans |s| < 2a")};
};

/// BRL on LawBase: \f$\dot s = -\varepsilon B(s)\f$ (brachistochrone()), with the reaching
/// time of Theorem 1.
template <std::floating_point T>
class Brl : public LawBase<T, BrlParams<T>> {
  using LawBase<T, BrlParams<T>>::p_;

 public:
  using LawBase<T, BrlParams<T>>::LawBase;

  /// s' = -eps B(s).
  [[nodiscard]] T operator()(T s) const noexcept { return -p_.epsilon * brachistochrone(s, p_.a); }

  /// Theorem 1, with C = brl_constant() and \f$v_0 = 2\arcsin\sqrt{|s_0| / 2a}\f$:
  /// \f[ t_r = \frac{1}{\varepsilon} \int_0^{v_0} \frac{\sin v}{\sin v + v}\,dv
  ///     \quad (|s_0| < 2a), \qquad
  ///     t_r = \frac{2}{\pi \varepsilon} \ln\frac{|s_0|}{2a} + \frac{C}{\varepsilon}
  ///     \quad (|s_0| \ge 2a). \f]
  [[nodiscard]] ReachingTime<T> reaching_time(T s0) const noexcept {
    const double m = std::abs(static_cast<double>(s0));
    const double two_a = 2.0 * static_cast<double>(p_.a);
    const double eps = static_cast<double>(p_.epsilon);
    double t = 0.0;
    if (m == 0.0) {
      t = 0.0;
    } else if (m >= two_a) {
      t = 2.0 / (std::numbers::pi * eps) * std::log(m / two_a) + brl_constant() / eps;
    } else {
      const double v0 = 2.0 * std::asin(std::sqrt(m / two_a));
      t = detail::gauss_legendre(detail::brl_integrand, 0.0, v0) / eps;
    }
    return ReachingTime<T>::finite(static_cast<T>(t));
  }
};

}  // namespace adrcsm
