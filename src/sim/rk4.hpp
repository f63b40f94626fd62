// adrcsm simulator: the one classic Runge-Kutta step of the project.
#pragma once

#include <cstddef>

namespace adrcsm::sim {

/// One classic RK4 step of y' = f(t, y) over h, in place:
///   y <- y + h/6 (k1 + 2 k2 + 2 k3 + k4).
/// f(t, y, dy) writes dy for any of the vectors it is handed (y itself or tmp, so it is
/// usually a generic lambda). n entries of y, k[0..3] and tmp are used. With
/// k1_known the caller has put f(t, y) in k[0] already (a plant that reuses its sample).
template <class Y, class K, class F>
void rk4_step(F&& f, double t, double h, std::size_t n, Y& y, K (&k)[4], K& tmp,
              bool k1_known = false) {
  if (!k1_known) f(t, y, k[0]);
  for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k[0][i];
  f(t + 0.5 * h, tmp, k[1]);
  for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k[1][i];
  f(t + 0.5 * h, tmp, k[2]);
  for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + h * k[2][i];
  f(t + h, tmp, k[3]);
  for (std::size_t i = 0; i < n; ++i)
    y[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
}

}  // namespace adrcsm::sim
