// adrcsm: what the reaching laws share: sgn, fal, the reaching-time result type and
// Theorem 1's constant (reaching_laws.hpp holds the laws themselves).
#pragma once

#include <cmath>
#include <concepts>
#include <limits>
#include <numbers>

namespace adrcsm {

/// What a reaching-time computation found.
enum class ReachKind {
  kFinite,        ///< s reaches 0 at `seconds`
  kAsymptotic,    ///< s tends to 0 but never reaches it: no finite reaching time
  kNoClosedForm,  ///< finite, but this law has no closed form for these parameters
};

/// The kind's key in JSON outputs: "finite", "asymptotic", "no-closed-form".
constexpr const char* reach_kind_key(ReachKind kind) noexcept {
  switch (kind) {
    case ReachKind::kFinite:
      return "finite";
    case ReachKind::kAsymptotic:
      return "asymptotic";
    case ReachKind::kNoClosedForm:
      return "no-closed-form";
  }
  return "";
}

/// A law's time from s0 to s = 0 when the law holds exactly, or why there is none to state.
template <std::floating_point T>
struct ReachingTime {
  ReachKind kind = ReachKind::kFinite;  ///< finite, asymptotic or without a closed form
  T seconds = T(0);  ///< valid for kFinite; +inf for kAsymptotic; NaN for kNoClosedForm

  /// s reaches 0 after t seconds.
  static constexpr ReachingTime finite(T t) noexcept { return {ReachKind::kFinite, t}; }
  /// s tends to 0 but never reaches it: seconds = +inf.
  static constexpr ReachingTime asymptotic() noexcept {
    return {ReachKind::kAsymptotic, std::numeric_limits<T>::infinity()};
  }
  /// Finite, but the law has no closed form for these parameters: seconds = NaN.
  static constexpr ReachingTime no_closed_form() noexcept {
    return {ReachKind::kNoClosedForm, std::numeric_limits<T>::quiet_NaN()};
  }
};

/// sgn with sgn(0) = 0.
template <std::floating_point T>
[[nodiscard]] constexpr T sgn(T s) noexcept {
  return static_cast<T>((T(0) < s) - (s < T(0)));
}

/// fal(s, alpha, delta): |s|^alpha sgn(s) outside |s| <= delta, the line s / delta^(1-alpha)
/// inside. Continuous at |s| = delta (both sides equal delta^alpha).
template <std::floating_point T>
[[nodiscard]] T fal(T s, T alpha, T delta) noexcept {
  const T m = std::abs(s);
  if (m > delta) return std::pow(m, alpha) * sgn(s);
  return s / std::pow(delta, T(1) - alpha);
}

namespace detail {

/// Gauss-Legendre rule on [lo, hi] with `kPanels` panels of `kNodes` nodes. The nodes are
/// found by Newton's method on P_n; no table is copied in.
template <int kNodes = 20, int kPanels = 4, class F>
double gauss_legendre(F&& f, double lo, double hi) noexcept {
  double x[kNodes];
  double w[kNodes];
  for (int i = 0; i < kNodes; ++i) {
    double z = std::cos(std::numbers::pi * (i + 0.75) / (kNodes + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= kNodes; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = kNodes * (z * p1 - p0) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = z;
    w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
  double sum = 0.0;
  const double h = (hi - lo) / kPanels;
  for (int p = 0; p < kPanels; ++p) {
    const double mid = lo + (p + 0.5) * h;
    for (int i = 0; i < kNodes; ++i) sum += w[i] * f(mid + 0.5 * h * x[i]);
  }
  return 0.5 * h * sum;
}

/// The Theorem 1 integrand after v = pi - u: sin(v) / (sin(v) + v), analytic on [0, pi]
/// with limit 1/2 at v = 0 (never evaluated there: Gauss nodes are interior).
inline double brl_integrand(double v) noexcept { return std::sin(v) / (std::sin(v) + v); }

}  // namespace detail

/// Theorem 1's constant C = int_0^pi sin(u)/(sin(u) - u + pi) du
///                        = int_0^pi sin(v)/(sin(v) + v) dv   (v = pi - u),
/// computed by Gauss-Legendre quadrature. It does not depend on a or epsilon.
inline double brl_constant() noexcept {
  return detail::gauss_legendre(detail::brl_integrand, 0.0, std::numbers::pi);
}

}  // namespace adrcsm
