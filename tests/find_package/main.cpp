// A project outside adrcsm that uses the installed core: one BRL + RESO update.
#include <adrcsm/adrcsm.hpp>
#include <cmath>

int main() {
  adrcsm::SlidingModeController ctl({.c1 = 10.0, .b0 = 1.0}, adrcsm::Brl<double>{},
                                    adrcsm::Reso<double>{});
  const double u = ctl.update({1.0, 0.0, 0.0}, {0.0, 0.0}, 1e-3);
  // e1 = 1, e2 = 0, s = 10 >= 2a: u = eps*(pi/2)*s = 5*pi/2*10.
  return std::abs(u - 25.0 * std::acos(-1.0)) < 1e-9 && ctl.faults() == 0 ? 0 : 1;
}
