// adrcsm: the sliding surface s = c1*e1 + e2, and the surface of order n.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>

#include "params.hpp"

namespace adrcsm {

/// Linear sliding surface s = c1 e1 + e2 with e1 = xd - x1, e2 = xd' - x1'.
/// On s = 0 the error obeys e1' = -c1 e1: it decays with time constant 1/c1.
template <std::floating_point T>
struct SlidingSurface {
  T c1{T(10)};  ///< slope [1/s], (0, inf)
  /// s = c1 e1 + e2.
  [[nodiscard]] constexpr T operator()(T e1, T e2) const noexcept { return c1 * e1 + e2; }
};

/// The highest plant order the core's order-n parts take.
inline constexpr int kMaxOrder = 6;

/// A plant order the order-n parts take: 1 to kMaxOrder.
template <int N>
concept PlantOrder = N >= 1 && N <= kMaxOrder;

/// The sliding surface of a plant of order N (the output's relative degree):
///
///   s = e^(N-1) + c_(N-2) e^(N-2) + ... + c_1 e' + c_0 e,    e = xd - y,
///
/// with e^(k) the k-th derivative of the error (errors[k] below). On s = 0 the error obeys
/// the differential equation of the polynomial p(q) = q^(N-1) + c_(N-2) q^(N-2) + ... + c_0,
/// so it decays when p is Hurwitz (every root in the open left half-plane), which
/// validate() checks. N = 2 is SlidingSurface with c_0 = c1; N = 1 is s = e (no
/// coefficient). from_bandwidth(lambda) gives p(q) = (q + lambda)^(N-1).
template <std::floating_point T, int N>
requires PlantOrder<N>
struct SurfaceN {
  static constexpr int kOrder = N;  ///< the plant order
  /// c_0, ..., c_(N-2): c_k multiplies e^(k) [1/s^(N-1-k)]
  std::array<T, N - 1> coefficients{};

  /// The surface (d/dt + lambda)^(N-1) e: c_k = C(N-1, k) lambda^(N-1-k), every root of p at
  /// -lambda. lambda > 0 for a Hurwitz surface (validate() says otherwise).
  [[nodiscard]] static constexpr SurfaceN from_bandwidth(T lambda) noexcept {
    SurfaceN s;
    for (int k = 0; k < N - 1; ++k) {
      T c = T(1);
      for (int j = 0; j < N - 1 - k; ++j) c *= lambda;
      s.coefficients[static_cast<std::size_t>(k)] = T(binomial(N - 1, k)) * c;
    }
    return s;
  }

  /// s = e^(N-1) + sum_k c_k e^(k), the sum from k = 0 up (for N = 2: c1 e1 + e2 exactly).
  [[nodiscard]] constexpr T operator()(const std::array<T, N>& errors) const noexcept {
    T s = errors[N - 1];
    for (std::size_t k = 0; k + 1 < N; ++k) s += coefficients[k] * errors[k];
    return s;
  }

  /// s' - e^(N) = sum_k c_k e^(k+1) plus x, in that order (for N = 2: c1 e2 + x; for N = 1: x).
  [[nodiscard]] constexpr T derivative_plus(const std::array<T, N>& errors, T x) const noexcept {
    if constexpr (N == 1) {
      return x;
    } else {
      T d = coefficients[0] * errors[1];
      for (std::size_t k = 1; k + 1 < N; ++k) d += coefficients[k] * errors[k + 1];
      return d + x;
    }
  }

  /// Empty when p is Hurwitz; otherwise names the coefficient (c_0 ... c_4) that is not
  /// finite, or the first entry of the Routh array's first column that is not positive and
  /// finite (value: that entry, not a coefficient; every entry positive <=> every root of p
  /// in the open left half-plane).
  [[nodiscard]] constexpr ParamError validate() const noexcept {
    constexpr const char* kNames[] = {"c_0", "c_1", "c_2", "c_3", "c_4", "c_5"};
    for (std::size_t k = 0; k + 1 < N; ++k) {
      const T c = coefficients[k];
      if (!(c - c == T(0)))
        return {"surface", kNames[k], static_cast<double>(c), "(-inf, inf), finite"};
    }
    if constexpr (N == 1) {
      return {};
    } else {
      // Rows of the Routh array of p, highest power first: a_0 = 1, a_i = c_(N-1-i).
      constexpr std::size_t kDeg = N - 1;
      std::array<T, kDeg + 1> a{};
      a[0] = T(1);
      for (std::size_t i = 1; i <= kDeg; ++i) a[i] = coefficients[kDeg - i];
      std::array<T, kDeg / 2 + 2> upper{}, lower{};
      for (std::size_t i = 0; 2 * i <= kDeg; ++i) upper[i] = a[2 * i];
      for (std::size_t i = 0; 2 * i + 1 <= kDeg; ++i) lower[i] = a[2 * i + 1];
      for (std::size_t row = 1; row <= kDeg; ++row) {
        const T lead = lower[0];
        if (!(lead > T(0) && lead - lead == T(0)))  // not positive, or not finite
          return {"surface", "Routh column of the coefficients", static_cast<double>(lead),
                  "(0, inf), every entry, for a Hurwitz p(q) = q^(n-1) + c_(n-2) q^(n-2) + ... "
                  "+ c_0"};
        // The ratio first: the products of two coefficients overflow where they are large
        // (float: from_bandwidth(1e6) at N = 6), the ratio and its product do not.
        const T ratio = upper[0] / lead;
        std::array<T, kDeg / 2 + 2> next{};
        for (std::size_t i = 0; i + 1 < next.size(); ++i)
          next[i] = upper[i + 1] - ratio * lower[i + 1];
        upper = lower;
        lower = next;
      }
      return {};
    }
  }

 private:
  static constexpr long binomial(int n, int k) noexcept {
    long r = 1;
    for (int j = 1; j <= k; ++j) r = r * (n - k + j) / j;
    return r;
  }
};

}  // namespace adrcsm
