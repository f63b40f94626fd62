// Numerical helpers for the tests, written independently of the core's own methods.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

namespace adrcsm_test {

/// +-m for m from lo up to (not reaching) hi, m growing by `ratio`: the values of s a
/// property over every s is checked at.
template <class T>
std::vector<T> signed_geometric(double lo, double hi, double ratio) {
  std::vector<T> out;
  for (double m = lo; m < hi; m *= ratio) {
    out.push_back(T(m));
    out.push_back(T(-m));
  }
  return out;
}

/// Romberg integration of a smooth f on [lo, hi] (trapezoid + Richardson extrapolation).
inline double romberg(const std::function<double(double)>& f, double lo, double hi,
                      int levels = 18) {
  double r[32][32];
  double h = hi - lo;
  r[0][0] = 0.5 * h * (f(lo) + f(hi));
  for (int i = 1; i < levels; ++i) {
    h *= 0.5;
    double sum = 0.0;
    const long n = 1L << (i - 1);
    for (long k = 0; k < n; ++k) sum += f(lo + static_cast<double>(2 * k + 1) * h);
    r[i][0] = 0.5 * r[i - 1][0] + h * sum;
    double factor = 1.0;
    for (int j = 1; j <= i; ++j) {
      factor *= 4.0;
      r[i][j] = r[i][j - 1] + (r[i][j - 1] - r[i - 1][j - 1]) / (factor - 1.0);
    }
    if (i > 5 && std::abs(r[i][i] - r[i - 1][i - 1]) < 1e-15 * std::abs(r[i][i])) return r[i][i];
  }
  return r[levels - 1][levels - 1];
}

/// Time at which the solution of s' = f(s) from s0 first reaches 0, by classic RK4 with
/// step h. A step whose stages or result would reach or cross 0 is retried with half the
/// step, so a law that is discontinuous or singular at 0 is approached from one side until
/// the step is below 1e-13 of t_max; +inf if 0 is not reached before t_max.
inline double rk4_crossing_time(const std::function<double(double)>& f, double s0, double h,
                                double t_max) {
  double s = s0, t = 0.0;
  auto same_side = [&](double v) { return v != 0.0 && std::signbit(v) == std::signbit(s); };
  while (t < t_max) {
    if (h < 1e-13 * t_max) return t;
    const double k1 = f(s);
    const double a2 = s + 0.5 * h * k1;
    const double k2 = f(a2);
    const double a3 = s + 0.5 * h * k2;
    const double k3 = f(a3);
    const double a4 = s + h * k3;
    const double k4 = f(a4);
    const double next = s + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    if (!same_side(a2) || !same_side(a3) || !same_side(a4) || !same_side(next)) {
      h *= 0.5;
      continue;
    }
    s = next;
    t += h;
  }
  return INFINITY;
}

}  // namespace adrcsm_test
