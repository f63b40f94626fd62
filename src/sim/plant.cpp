#include "plant.hpp"

#include <array>
#include <cassert>

#include "rk4.hpp"

namespace adrcsm::sim {

void Plant::step(double t, double h, std::span<double> x, std::span<const double> u) const {
  const std::size_t n = x.size();
  assert(n <= kMaxState);
  std::array<double, kMaxState> k[4], tmp;
  rk4_step(
      [&](double tt, const auto& y, std::array<double, kMaxState>& dy) {
        derivative(tt, std::span<const double>(y.data(), n), u, std::span<double>(dy.data(), n));
      },
      t, h, n, x, k, tmp);
}

}  // namespace adrcsm::sim
