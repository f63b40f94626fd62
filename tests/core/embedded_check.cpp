// Compiled with -fno-exceptions -fno-rtti -Werror: every law, observer and the controllers
// (of order 2 and 3) in float, as firmware would use them. Runs a short loop and checks the result
// is finite.
#include <cmath>
#include <cstdio>

#include "adrcsm/adrcsm.hpp"

namespace {

template <class Law, class Obs>
bool loop(const Law& law, const Obs& obs) {
  using adrcsm::ParamError;
  const adrcsm::ControllerParams<float> p{.c1 = 10.0f, .b0 = 1.0f, .u_max = 50.0f};
  if (p.validate() || law.params().validate()) return false;
  adrcsm::SlidingModeController<Law, Obs> ctl(p, law, obs);
  float x1 = 0.0f, x2 = 0.0f;
  const float dt = 1e-3f;
  for (int k = 0; k < 2000; ++k) {
    const float t = static_cast<float>(k) * dt;
    const adrcsm::Reference<float> r{std::sin(t), std::cos(t), -std::sin(t)};
    const adrcsm::Measurement<float> m{x1, x2, -(std::sin(x1) + x2)};
    const float u = ctl.update(r, m, dt);
    // Nominal plant, forward Euler: x1' = x2, x2' = sin(x1) + x2 + u.
    const float dx1 = x2, dx2 = std::sin(x1) + x2 + u;
    x1 += dt * dx1;
    x2 += dt * dx2;
  }
  return std::isfinite(x1) && std::abs(std::sin(2.0f) - x1) < 0.1f && ctl.faults() == 0u;
}

// Order 3, y''' = sin(y) + u, with LESO of order 4 from y alone.
bool loop3(adrcsm::Discretization method) {
  using namespace adrcsm;
  SlidingModeControllerN<Sprl<float>, LesoN<float, 3>, 3> ctl(
      {.surface = SurfaceN<float, 3>::from_bandwidth(10.0f), .b0 = 1.0f, .u_max = 500.0f},
      Sprl<float>(SprlParams<float>{.epsilon = 20.0f}),
      LesoN<float, 3>(LesoParams<float>{.omega0 = 100.0f, .method = method}));
  float x[3] = {0.0f, 0.0f, 0.0f};
  const float dt = 1e-3f;
  for (int k = 0; k < 3000; ++k) {
    const float t = static_cast<float>(k) * dt;
    const float u =
        ctl.update({{std::sin(t), std::cos(t), -std::sin(t), -std::cos(t)}}, {.y = x[0]}, dt);
    const float d[3] = {x[1], x[2], std::sin(x[0]) + u};
    for (int i = 0; i < 3; ++i) x[i] += dt * d[i];
  }
  return std::isfinite(x[0]) && std::abs(std::sin(3.0f) - x[0]) < 0.1f && ctl.faults() == 0u;
}

}  // namespace

int main() {
  using namespace adrcsm;
  const Brl<float> brl(BrlParams<float>{.epsilon = 30.0f, .a = 0.5f});
  bool ok = true;
  ok &= loop(Crl<float>(CrlParams<float>{.epsilon = 30.0f}), ModelObserver<float>{});
  ok &= loop(Prl<float>(PrlParams<float>{.epsilon = 30.0f, .alpha = 0.5f}), ModelObserver<float>{});
  ok &= loop(Erl<float>(ErlParams<float>{.epsilon = 30.0f}), ModelObserver<float>{});
  ok &= loop(Sprl<float>(SprlParams<float>{.epsilon = 30.0f}), ModelObserver<float>{});
  ok &= loop(Dhrl<float>(DhrlParams<float>{.k1 = 30.0f}), ModelObserver<float>{});
  ok &= loop(Gao<float>(GaoParams<float>{.epsilon = 30.0f, .q = 10.0f}), ModelObserver<float>{});
  ok &= loop(SampledSafe(brl), ModelObserver<float>{});
  ok &= loop(SampledSafe(brl), Reso<float>(ResoParams<float>{.omega0 = 10.0f}));
  const SampledBand<float> band = analyse_band(brl, 1e-3f, 0.0f, 1.0f);
  ok &= band.settling == Settling::kCycle && band.cycle == 2;
  ok &= analyse_band(SampledSafe(brl), 1e-3f, 1.0f, 1.0f).band <= 1.001e-3f;
  ok &= loop(brl, NoObserver<float>{});
  ok &= loop(brl, Reso<float>(ResoParams<float>{.omega0 = 10.0f}));
  ok &= loop(brl, Usde<float>(UsdeParams<float>{.k = 0.1f}));
  ok &= loop(brl, Leso<float>(LesoParams<float>{.omega0 = 60.0f}));
  ok &= loop(brl, Leso<float>(LesoParams<float>{.omega0 = 60.0f,
                                                .method = Discretization::kZeroOrderHold}));
  ok &= loop3(Discretization::kForwardEuler);
  ok &= loop3(Discretization::kZeroOrderHold);
  const ParamError bad = BrlParams<float>{.epsilon = -1.0f}.validate();
  ok &= bool(bad);
  ok &= brl.reaching_time(6.0f).kind == ReachKind::kFinite;
  std::puts(ok ? "embedded check passed" : "embedded check FAILED");
  return ok ? 0 : 1;
}
