// adrcsm: the sliding surface s = c1*e1 + e2.
#pragma once

#include <concepts>

namespace adrcsm {

/// Linear sliding surface s = c1 e1 + e2 with e1 = xd - x1, e2 = xd' - x1'.
/// On s = 0 the error obeys e1' = -c1 e1: it decays with time constant 1/c1.
template <std::floating_point T>
struct SlidingSurface {
  T c1{T(10)};  ///< slope [1/s], (0, inf)
  /// s = c1 e1 + e2.
  [[nodiscard]] constexpr T operator()(T e1, T e2) const noexcept { return c1 * e1 + e2; }
};

}  // namespace adrcsm
