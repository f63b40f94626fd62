#include "plant.hpp"

#include <array>
#include <cassert>

namespace adrcsm::sim {

void Plant::step(double t, double h, std::span<double> x, std::span<const double> u) const {
  const std::size_t n = x.size();
  assert(n <= kMaxState);
  std::array<double, kMaxState> k1, k2, k3, k4, tmp;
  auto view = [n](std::array<double, kMaxState>& a) { return std::span<double>(a.data(), n); };
  derivative(t, x, u, view(k1));
  for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
  derivative(t + 0.5 * h, view(tmp), u, view(k2));
  for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
  derivative(t + 0.5 * h, view(tmp), u, view(k3));
  for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + h * k3[i];
  derivative(t + h, view(tmp), u, view(k4));
  for (std::size_t i = 0; i < n; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

}  // namespace adrcsm::sim
