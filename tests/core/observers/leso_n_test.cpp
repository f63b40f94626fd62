// LESO of order N + 1: its N = 2 case against Leso's closed forms, its zero-order hold against
// a fine RK4 of its own equations with the inputs held, its convergence to the states of a
// chain of integrators under a constant disturbance, at every order 1 to 6.
#include "adrcsm/observers/leso_n.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

namespace adrcsm {
namespace {

// A pseudo-random input sequence in [-1, 1], the same on every run.
double wave(int k, double phase) { return std::sin(0.37 * k + phase) * std::cos(0.11 * k); }

TEST(LesoN, OrderTwoIsLesoWithinRounding) {
  for (const Discretization method :
       {Discretization::kForwardEuler, Discretization::kZeroOrderHold})
    for (const double dt : {1e-3, 0.02, 0.3}) {  // 0.3: beyond Euler's 2 / omega0
      if (method == Discretization::kForwardEuler && dt > 0.05) continue;
      const LesoParams<double> p{.omega0 = 40.0, .method = method};
      Leso<double> closed(p);
      LesoN<double, 2> general(p);
      double worst = 0.0;
      for (int k = 0; k < 400; ++k) {
        const ObserverSignals<double> sig{.y = wave(k, 0.3), .b0 = 2.5};
        const double u = 3.0 * wave(k, 1.1);
        ASSERT_TRUE(closed.advance(sig, u, dt));
        ASSERT_TRUE(general.advance(sig, u, dt));
        const auto a = closed.state(), b = general.state();
        // Entry i is of size omega0^i with inputs of size 1: compare on that scale.
        for (std::size_t i = 0; i < 3; ++i)
          worst = std::max(worst, std::abs(a[i] - b[i]) / std::pow(40.0, double(i)));
      }
      EXPECT_LT(worst, 1e-12) << "dt " << dt << " method " << static_cast<int>(method);
      EXPECT_EQ(general.rate_estimates()[0], general.state()[1]);
      EXPECT_EQ(general.estimate({}), -general.state()[2]);
    }
}

// One zero-order-hold step against 4000 RK4 steps of rates() with y, u held.
template <int N>
void zoh_against_rk4() {
  for (const double h : {0.01, 0.5, 3.0, 12.0}) {
    const double w = 30.0, dt = h / w;
    const LesoParams<double> p{.omega0 = w, .method = Discretization::kZeroOrderHold};
    LesoN<double, N> zoh(p), fine(p);
    typename LesoN<double, N>::State x0{};
    for (std::size_t i = 0; i <= N; ++i) x0[i] = std::pow(w, double(i)) * wave(int(i), 0.7);
    zoh.set_state(x0);
    fine.set_state(x0);
    const ObserverSignals<double> sig{.y = 0.8, .b0 = -1.7};
    const double u = 0.45;
    ASSERT_TRUE(zoh.advance(sig, u, dt));
    const int steps = 4000;
    const double hs = dt / steps;
    for (int k = 0; k < steps; ++k) {
      auto x = fine.state();
      const auto k1 = fine.rates(sig, u);
      auto at = [&](const auto& d, double c) {
        auto y = x;
        for (std::size_t i = 0; i <= N; ++i) y[i] += c * d[i];
        fine.set_state(y);
        return fine.rates(sig, u);
      };
      const auto k2 = at(k1, hs / 2), k3 = at(k2, hs / 2), k4 = at(k3, hs);
      for (std::size_t i = 0; i <= N; ++i) x[i] += hs / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
      fine.set_state(x);
    }
    // Entry i is of size omega0^i: compare on that scale.
    for (std::size_t i = 0; i <= N; ++i)
      EXPECT_NEAR(zoh.state()[i] / std::pow(w, double(i)), fine.state()[i] / std::pow(w, double(i)),
                  1e-11)
          << "N " << N << " h " << h << " entry " << i;
  }
}

TEST(LesoN, ZeroOrderHoldIsTheHeldInputsExactStep) {
  [&]<int... N>(std::integer_sequence<int, N...>) { (zoh_against_rk4<N + 1>(), ...); }
  (std::make_integer_sequence<int, kMaxOrder>{});
}

// y^(N) = f + b0 u with f constant and u(t) = (sin^(N)(t) - f) / b0, from rest: y = sin t
// (once the start is forgotten). The estimation errors obey e' = M e (f' = 0, u known),
// every pole at -omega0, so after 100 / omega0 they are gone to rounding, which the
// estimate of y^(i) sees amplified by about omega0^i (the tolerance's scale). The
// observer's continuous equations (rates()) are integrated by RK4 with y(t) and u(t) at
// every stage; a sampled observer would see them held, which is not this test's question.
template <int N>
void converges() {
  const double w = 20.0, f = 3.0, b0 = 0.5, dt = 2e-4;
  LesoN<double, N> obs({.omega0 = w});
  auto truth = [](double t, std::size_t i) {  // sin^(i)(t)
    const double v[4] = {std::sin(t), std::cos(t), -std::sin(t), -std::cos(t)};
    return v[i % 4];
  };
  using State = typename LesoN<double, N>::State;
  auto rates_at = [&](const State& x, double t) {
    obs.set_state(x);
    return obs.rates({.y = truth(t, 0), .b0 = b0}, (truth(t, N) - f) / b0);
  };
  State x{};
  const int steps = 25000;  // 5 s = 100 / omega0
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    auto shifted = [&](const State& d, double c) {
      State y = x;
      for (std::size_t i = 0; i <= N; ++i) y[i] += c * d[i];
      return y;
    };
    const State k1 = rates_at(x, t), k2 = rates_at(shifted(k1, dt / 2), t + dt / 2),
                k3 = rates_at(shifted(k2, dt / 2), t + dt / 2),
                k4 = rates_at(shifted(k3, dt), t + dt);
    for (std::size_t i = 0; i <= N; ++i) x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  obs.set_state(x);
  const double t = steps * dt;
  EXPECT_NEAR(x[0], truth(t, 0), 1e-10) << "N " << N;
  for (std::size_t i = 1; i < N; ++i)
    EXPECT_NEAR(obs.rate_estimates()[i - 1], truth(t, i), 1e-10 * std::pow(w, double(i)))
        << "N " << N << " y^(" << i << ")";
  EXPECT_NEAR(-obs.estimate({}), f, 1e-10 * std::pow(w, double(N))) << "N " << N;
}

TEST(LesoN, ConvergesToTheChainsStatesAndItsConstantDisturbance) {
  [&]<int... N>(std::integer_sequence<int, N...>) { (converges<N + 1>(), ...); }
  (std::make_integer_sequence<int, kMaxOrder>{});
}

TEST(LesoN, GainsPlaceEveryPoleAtMinusOmega0) {
  // Characteristic polynomial of M = A - L e1^T: s^(N+1) + l_1 s^N + ... + l_(N+1) equals
  // (s + w)^(N+1): so p(-w) = 0 and every derivative below the (N+1)-th vanishes there; here
  // it is checked as p(q) = (q + w)^(N+1) at points away from -w.
  const LesoN<double, 4> obs({.omega0 = 7.0});
  const auto l = obs.gains();
  for (const double q : {-3.0, 0.5, 2.0}) {
    double p = 1.0;
    for (std::size_t i = 0; i < l.size(); ++i) p = p * q + l[i];
    EXPECT_NEAR(p, std::pow(q + 7.0, 5.0), 1e-9 * std::pow(std::abs(q) + 7.0, 5.0));
  }
}

TEST(LesoN, FloatAndAStateOutOfRangeRestarts) {
  LesoN<float, 3> obs({.omega0 = 20.0f, .method = Discretization::kZeroOrderHold});
  EXPECT_TRUE(obs.advance({.y = 1.0f}, 0.5f, 1e-3f));
  EXPECT_FALSE(obs.advance({.y = 3e38f}, 0.5f, 1e-3f));
  const auto z = obs.state();
  for (float v : z) EXPECT_EQ(v, 0.0f);
  EXPECT_EQ(obs.max_stable_step(), std::numeric_limits<float>::infinity());
  const LesoN<float, 3> euler({.omega0 = 20.0f});
  EXPECT_EQ(euler.max_stable_step(), 0.1f);
}

}  // namespace
}  // namespace adrcsm
