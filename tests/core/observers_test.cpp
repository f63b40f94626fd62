#include "adrcsm/observers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "support/type_lists.hpp"

namespace adrcsm {
namespace {

// Signals consistent with e2' = xd'' + e3 - b0 u for a chosen e2(t), u(t), xd''(t):
// e2 = sin(t), u = cos(2t), xd'' = 0.3 sin(3t), so e3 = cos(t) - 0.3 sin(3t) + b0 cos(2t)
// and sup|e3'| <= 1 + 0.9 + 2 b0.
struct KnownDisturbance {
  double b0 = 2.0;
  double e2(double t) const { return std::sin(t); }
  double u(double t) const { return std::cos(2 * t); }
  double xdd(double t) const { return 0.3 * std::sin(3 * t); }
  double e3(double t) const { return std::cos(t) - xdd(t) + b0 * u(t); }
  double e3_rate_bound() const { return 1.0 + 0.9 + 2.0 * b0; }
  ObserverSignals<double> at(double t) const {
    ObserverSignals<double> s;
    s.e2 = e2(t);
    s.xd_ddot = xdd(t);
    s.b0 = b0;
    return s;
  }
};

class ResoBound : public ::testing::TestWithParam<Discretization> {};

TEST_P(ResoBound, ErrorStaysWithinTheSectionFourBound) {
  // |e_d(t)| <= |e_d(0)| exp(-w0 t) + sup|e3'| / w0, plus the O(dt) of the discretisation.
  const KnownDisturbance d;
  const double dt = 1e-4;
  for (double w0 : {5.0, 10.0, 40.0}) {
    Reso<double> obs({.omega0 = w0, .e3_hat0 = 0.0, .method = GetParam()});
    const double ed0 = d.e3(0.0);
    double worst_steady = 0.0;
    for (int k = 0; k < 100000; ++k) {
      const double t = k * dt;
      const auto sig = d.at(t);
      const double ed = d.e3(t) - obs.estimate(sig);
      const double bound = std::abs(ed0) * std::exp(-w0 * t) + d.e3_rate_bound() / w0;
      ASSERT_LE(std::abs(ed), bound + 2e-3) << "w0 = " << w0 << ", t = " << t;
      if (t > 5.0) worst_steady = std::max(worst_steady, std::abs(ed));
      obs.advance(sig, d.u(t), dt);
    }
    // The bound is not vacuous: the error really is of order sup|e3'|/w0.
    EXPECT_GT(worst_steady, 0.1 * d.e3_rate_bound() / w0) << "w0 = " << w0;
  }
}

INSTANTIATE_TEST_SUITE_P(BothMethods, ResoBound,
                         ::testing::Values(Discretization::kForwardEuler,
                                           Discretization::kZeroOrderHold));

TEST(Reso, StartsFromTheGivenEstimate) {
  Reso<double> obs({.omega0 = 10.0, .e3_hat0 = 1.5});
  ObserverSignals<double> sig;
  sig.e2 = 0.7;
  EXPECT_DOUBLE_EQ(obs.estimate(sig), 1.5);
  obs.start(sig);
  EXPECT_DOUBLE_EQ(obs.estimate(sig), 1.5);
  EXPECT_DOUBLE_EQ(obs.z(), 1.5 - 10.0 * 0.7);
  obs.advance(sig, 3.0, 1e-3);
  obs.reset();
  sig.e2 = -0.2;
  EXPECT_DOUBLE_EQ(obs.estimate(sig), 1.5);
}

TEST(Reso, ZeroOrderHoldIsExactForHeldInputs) {
  // With e2, u, xd'' constant, z' = -w0 z + f has z(t) = f/w0 + (z0 - f/w0) exp(-w0 t).
  const double w0 = 10.0, dt = 0.05;
  Reso<double> obs({.omega0 = w0, .method = Discretization::kZeroOrderHold});
  ObserverSignals<double> sig;
  sig.e2 = 0.3;
  sig.xd_ddot = 0.1;
  sig.b0 = 1.0;
  const double u = 2.0;
  const double z0 = -w0 * sig.e2;
  obs.start(sig);
  const double f = -w0 * w0 * sig.e2 + w0 * (sig.b0 * u - sig.xd_ddot);
  for (int k = 1; k <= 20; ++k) {
    obs.advance(sig, u, dt);
    EXPECT_NEAR(obs.z(), f / w0 + (z0 - f / w0) * std::exp(-w0 * k * dt), 1e-12);
  }
}

// --- USDE ---------------------------------------------------------------------------------

TEST(Usde, FiltersFollowTheAnalyticStepResponse) {
  // k v_f' + v_f = v with v a unit step from zero: v_f(t) = 1 - exp(-t/k). Exact at the
  // samples with ZOH; with Euler v_f(n dt) = 1 - (1 - dt/k)^n, which tends to it as dt -> 0.
  const double k = 0.1;
  ObserverSignals<double> sig;
  sig.e2 = 1.0;
  sig.xd_ddot = -2.0;
  for (auto method : {Discretization::kZeroOrderHold, Discretization::kForwardEuler}) {
    const double dt = 1e-3;
    Usde<double> obs({.k = k, .method = method});
    for (int n = 1; n <= 500; ++n) {
      obs.advance(sig, 3.0, dt);
      const double analytic = 1.0 - std::exp(-n * dt / k);
      const double expected =
          method == Discretization::kZeroOrderHold ? analytic : 1.0 - std::pow(1.0 - dt / k, n);
      ASSERT_NEAR(obs.e2_filtered(), expected, 1e-12);
      ASSERT_NEAR(obs.xd_ddot_filtered(), -2.0 * expected, 1e-12);
      ASSERT_NEAR(obs.u_filtered(), 3.0 * expected, 1e-12);
      ASSERT_NEAR(obs.e2_filtered(), analytic, 0.5 * dt / k);
    }
  }
}

TEST(Usde, EstimatesTheFilteredDisturbance) {
  // The USDE error obeys k err' + err = k e3', so after the start-up transient
  // |err| <= k sup|e3'| (plus discretisation).
  const KnownDisturbance d;
  const double k = 0.02, dt = 1e-5;
  Usde<double> obs({.k = k});
  double worst = 0.0;
  for (int n = 0; n < 400000; ++n) {
    const double t = n * dt;
    const auto sig = d.at(t);
    const double e3_hat = obs.estimate(sig);
    if (t > 1.0) worst = std::max(worst, std::abs(d.e3(t) - e3_hat));
    obs.advance(sig, d.u(t), dt);
  }
  EXPECT_LT(worst, k * d.e3_rate_bound() + 1e-3);
  EXPECT_GT(worst, 0.1 * k * d.e3_rate_bound());
}

// --- LESO ---------------------------------------------------------------------------------

class LesoRecovery : public ::testing::TestWithParam<Discretization> {};

TEST_P(LesoRecovery, RecoversRateAndDisturbanceFromTheOutputAlone) {
  // x1'' = f(t) + b0 u with f = 2 sin(0.5 t) + 1 and u = cos(t); y = x1 is all the observer
  // sees. Quasi-static errors: x1' - z2 -> 3 f'/w0^2, f - z3 -> 3 f'/w0 (poles at -w0).
  const double w0 = 100.0, b0 = 1.5, dt = 1e-5;
  auto f = [](double t) { return 2.0 * std::sin(0.5 * t) + 1.0; };
  auto f_dot = [](double t) { return std::cos(0.5 * t); };
  auto u = [](double t) { return std::cos(t); };
  // Exact plant solution: x1' = int (f + b0 u) = -4 cos(0.5 t) + t + b0 sin(t) + 4,
  // x1 = -8 sin(0.5 t) + t^2/2 - b0 cos(t) + 4 t + b0 (from x1(0) = 0, x1'(0) = 0).
  auto x1 = [&](double t) {
    return -8 * std::sin(0.5 * t) + t * t / 2 - b0 * std::cos(t) + 4 * t + b0;
  };
  auto x1_dot = [&](double t) { return -4 * std::cos(0.5 * t) + t + b0 * std::sin(t) + 4; };
  Leso<double> obs({.omega0 = w0, .method = GetParam()});
  for (int n = 0; n < 600000; ++n) {
    const double t = n * dt;
    ObserverSignals<double> sig;
    sig.y = x1(t);
    sig.b0 = b0;
    const double rate = obs.rate_estimate();
    const double e3_hat = obs.estimate(sig);
    if (t > 0.5) {
      // The estimate of sample k is predicted from y up to k - 1: it lags by up to
      // dt sup|x1''| = dt (3 + b0).
      ASSERT_NEAR(x1_dot(t) - rate, 3 * f_dot(t) / (w0 * w0), 2e-5 + dt * (3 + b0)) << "t = " << t;
      ASSERT_NEAR(f(t) - (-e3_hat), 3 * f_dot(t) / w0, 2e-3) << "t = " << t;
    }
    obs.advance(sig, u(t), dt);
  }
}

INSTANTIATE_TEST_SUITE_P(BothMethods, LesoRecovery,
                         ::testing::Values(Discretization::kForwardEuler,
                                           Discretization::kZeroOrderHold));

TEST(Leso, ZeroOrderHoldAgreesWithFineEuler) {
  // One coarse ZOH step equals many fine Euler steps of the same held inputs.
  LesoParams<double> p{.omega0 = 30.0, .method = Discretization::kZeroOrderHold};
  Leso<double> zoh(p);
  p.method = Discretization::kForwardEuler;
  Leso<double> euler(p);
  ObserverSignals<double> sig;
  sig.y = 0.4;
  sig.b0 = 2.0;
  zoh.start(sig);
  euler.start(sig);
  sig.y = 1.0;
  zoh.advance(sig, 0.5, 0.01);
  for (int i = 0; i < 100000; ++i) euler.advance(sig, 0.5, 1e-7);
  EXPECT_NEAR(zoh.z1(), euler.z1(), 1e-5);
  EXPECT_NEAR(zoh.z2(), euler.z2(), 1e-3);
  EXPECT_NEAR(zoh.z3(), euler.z3(), 1e-1 * std::max(1.0, std::abs(euler.z3())) * 1e-3);
}

}  // namespace
}  // namespace adrcsm

namespace adrcsm {
namespace {

// Forward-Euler advance() is state + dt * rates(): the continuous dynamics a simulator
// integrates are the ones the sampled observer steps.
template <class Obs>
void expect_euler_is_state_plus_dt_rates(Obs obs) {
  ObserverSignals<double> sig;
  sig.y = 0.3;
  sig.e2 = -0.4;
  sig.xd_ddot = 0.7;
  sig.b0 = 1.3;
  obs.start(sig);
  auto x = obs.state();
  for (auto& v : x) v += 0.25;  // away from the initial state
  obs.set_state(x);
  const auto r = obs.rates(sig, 2.0);
  obs.advance(sig, 2.0, 1e-3);
  const auto next = obs.state();
  for (std::size_t i = 0; i < x.size(); ++i)
    EXPECT_NEAR(next[i], x[i] + 1e-3 * r[i], 1e-12) << Obs::kName << " state " << i;
}

TEST(Rates, EulerAdvanceIsStatePlusDtRates) {
  expect_euler_is_state_plus_dt_rates(Reso<double>({.omega0 = 12.0}));
  expect_euler_is_state_plus_dt_rates(Usde<double>({.k = 0.05}));
  expect_euler_is_state_plus_dt_rates(Leso<double>({.omega0 = 40.0}));
}

TEST(Rates, SetStateStartsTheObserver) {
  // A state set before the first sample is kept: the first estimate does not re-initialise.
  Reso<double> obs({.omega0 = 10.0, .e3_hat0 = 5.0});
  obs.set_state({2.0});
  ObserverSignals<double> sig;
  sig.e2 = 0.1;
  EXPECT_DOUBLE_EQ(obs.estimate(sig), 2.0 + 10.0 * 0.1);
}

}  // namespace
}  // namespace adrcsm

namespace adrcsm {
namespace {

TEST(Leso, StartsFromTheFirstOutputAndAgainAfterReset) {
  Leso<double> obs({.omega0 = 20.0});
  ObserverSignals<double> sig;
  sig.y = 0.7;
  EXPECT_DOUBLE_EQ(obs.estimate(sig), 0.0);
  EXPECT_DOUBLE_EQ(obs.rate_estimate(), 0.0);
  obs.advance(sig, 1.0, 1e-3);
  // Started at (0.7, 0, 0), then one Euler step with zero innovation: z1 unchanged.
  EXPECT_DOUBLE_EQ(obs.z1(), 0.7);
  EXPECT_DOUBLE_EQ(obs.z2(), 1e-3 * sig.b0 * 1.0);
  obs.reset();
  sig.y = -0.3;
  obs.advance(sig, 0.0, 1e-3);
  EXPECT_DOUBLE_EQ(obs.z1(), -0.3);
}

TEST(Leso, ZeroOrderHoldFollowsAChangeOfB0) {
  // The cached discretisation is rebuilt when b0 changes: after a step with b0 = 1, a step
  // with b0 = 2 equals that of an observer that always had b0 = 2 from the same state.
  LesoParams<double> p{.omega0 = 30.0, .method = Discretization::kZeroOrderHold};
  Leso<double> a(p), b(p);
  ObserverSignals<double> sig;
  sig.y = 0.2;
  sig.b0 = 1.0;
  a.advance(sig, 3.0, 0.01);
  b.set_state(a.state());
  sig.b0 = 2.0;
  a.advance(sig, 3.0, 0.01);
  Leso<double> fresh(p);
  fresh.set_state(b.state());
  fresh.advance(sig, 3.0, 0.01);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(a.state()[i], fresh.state()[i]);
}

}  // namespace
}  // namespace adrcsm

namespace adrcsm {
namespace {

// The LESO's exact-ZOH matrices against a reference computed in 200-digit decimal
// arithmetic by two independent methods (generic scaling and squaring of the 5 x 5
// augmented matrix, and the closed form of docs/maths.md), which agree to 1e-60:
// `python3 scripts/leso_zoh_reference.py` printed tests/core/data/leso_zoh_reference.csv
// (b0 = 1.5), omega0 in {1, 50, 100, 500, 5000} and dt in {1e-4, 1e-3, 1e-2}.
struct ZohReference {
  double omega0, dt;
  double phi[9];    // row-major
  double gamma[6];  // row-major, columns (u, y)
};

// The rows of the reference file (strtod reads each 21-digit number to its nearest double).
std::vector<ZohReference> zoh_reference() {
  std::ifstream in(ADRCSM_TEST_DATA_DIR "/leso_zoh_reference.csv");
  std::string line;
  std::getline(in, line);  // the header
  std::vector<ZohReference> out;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');)
      v.push_back(std::strtod(cell.c_str(), nullptr));
    if (v.size() != 17) ADD_FAILURE() << "a row of 17 numbers expected: " << line;
    if (v.size() != 17) continue;
    ZohReference r{v[0], v[1], {}, {}};
    std::copy(v.begin() + 2, v.begin() + 11, r.phi);
    std::copy(v.begin() + 11, v.end(), r.gamma);
    out.push_back(r);
  }
  return out;
}

// Phi and Gamma as the observer applies them: z+ = Phi z + Gamma (u, y), column by column
// from unit states and inputs.
struct ZohMatrices {
  double phi[3][3], gamma[3][2];
};
ZohMatrices zoh_matrices(double omega0, double dt, double b0) {
  ZohMatrices out{};
  auto step = [&](std::array<double, 3> z, double u, double y) {
    Leso<double> obs({.omega0 = omega0, .method = Discretization::kZeroOrderHold});
    obs.set_state(z);
    ObserverSignals<double> sig;
    sig.y = y;
    sig.b0 = b0;
    EXPECT_TRUE(obs.advance(sig, u, dt));
    return obs.state();
  };
  for (int j = 0; j < 3; ++j) {
    std::array<double, 3> e{};
    e[j] = 1.0;
    const auto col = step(e, 0.0, 0.0);
    for (int i = 0; i < 3; ++i) out.phi[i][j] = col[i];
  }
  const auto gu = step({}, 1.0, 0.0), gy = step({}, 0.0, 1.0);
  for (int i = 0; i < 3; ++i) {
    out.gamma[i][0] = gu[i];
    out.gamma[i][1] = gy[i];
  }
  return out;
}

TEST(Leso, ZeroOrderHoldMatricesAgreeWithAHighPrecisionReference) {
  // Entry by entry, relative: omega0 * dt from 1e-4 to 50, entries from 1e-22 to 1e7.
  // The generic scaling and squaring used before was off by 7e-11 at omega0 = 500,
  // dt = 1e-2, and by 2e9 (no digit right) in the smallest entries at omega0 = 5000.
  double worst = 0.0;
  const std::vector<ZohReference> reference = zoh_reference();
  ASSERT_EQ(reference.size(), 15u) << "5 omega0 times 3 dt";
  for (const auto& ref : reference) {
    const ZohMatrices m = zoh_matrices(ref.omega0, ref.dt, 1.5);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const double r = ref.phi[3 * i + j], err = std::abs(m.phi[i][j] - r) / std::abs(r);
        worst = std::max(worst, err);
        EXPECT_LE(err, 1e-13) << "Phi[" << i << "][" << j << "], omega0 = " << ref.omega0
                              << ", dt = " << ref.dt << ": " << m.phi[i][j] << " vs " << r;
      }
      for (int j = 0; j < 2; ++j) {
        const double r = ref.gamma[2 * i + j], err = std::abs(m.gamma[i][j] - r) / std::abs(r);
        worst = std::max(worst, err);
        EXPECT_LE(err, 1e-13) << "Gamma[" << i << "][" << j << "], omega0 = " << ref.omega0
                              << ", dt = " << ref.dt << ": " << m.gamma[i][j] << " vs " << r;
      }
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("worst relative error of Phi and Gamma: %.3g\n", worst);
}

// --- max_stable_step(): the bound the simulator warns with, against the observer itself ----

// An observer of type O with its default parameters, stepped by forward Euler (euler = true)
// or the exact ZOH step where its parameters choose (a `method`); any observer of
// AllObservers, with no entry of its own.
template <class O>
O stability_observer(bool euler) {
  typename O::Params p{};
  if constexpr (requires { p.method; })
    p.method = euler ? Discretization::kForwardEuler : Discretization::kZeroOrderHold;
  return O(p);
}

// The largest |state| after `steps` steps of dt from state (1, 1, ...) with every input 0,
// relative to the start: the observer's error dynamics alone.
template <class O>
double growth(O obs, double dt, int steps) {
  typename O::State x{};
  for (auto& v : x) v = 1.0;
  obs.set_state(x);
  const ObserverSignals<double> zero{
      .y = 0.0, .e2 = 0.0, .xd_ddot = 0.0, .b0 = 1.0, .e3_model = 0.0};
  for (int k = 0; k < steps; ++k) obs.advance(zero, 0.0, dt);
  double most = 0.0;
  for (const double v : obs.state()) most = std::max(most, std::abs(v));
  return most;
}

template <class O>
class EveryObserverStability : public ::testing::Test {};
TYPED_TEST_SUITE(EveryObserverStability, adrcsm_test::TypesOf<AllObservers<double>>);

TYPED_TEST(EveryObserverStability, EulerDecaysBelowTheLimitAndGrowsAboveItZohNever) {
  using O = TypeParam;
  const O euler = stability_observer<O>(true);
  const double limit = euler.max_stable_step();
  if constexpr (O::kStates == 0) {
    EXPECT_EQ(limit, std::numeric_limits<double>::infinity());
  } else {
    ASSERT_TRUE(std::isfinite(limit));
    // 500 steps: (1 - 0.9 * 2)^500 decays past the k^2 growth of LESO's triple pole;
    // (1 - 1.1 * 2)^500 = 1.2^500 grows without overflowing.
    EXPECT_LT(growth(euler, 0.9 * limit, 500), 1e-6) << "below the limit";
    EXPECT_GT(growth(euler, 1.1 * limit, 500), 1e6) << "above the limit";
    const O zoh = stability_observer<O>(false);
    EXPECT_EQ(zoh.max_stable_step(), std::numeric_limits<double>::infinity());
    EXPECT_LT(growth(zoh, 100.0 * limit, 500), 1e-6) << "ZOH at 100 times Euler's limit";
  }
}

// kReadsModelE3 says whether the estimate reads the model's e3 (the simulator computes e3
// only for such an observer): the same observer fed the same signals with two different
// e3_model values estimates differently within a few samples exactly when it says so.
TYPED_TEST(EveryObserverStability, ReadsModelE3ExactlyWhenItsEstimateDependsOnIt) {
  using O = TypeParam;
  auto estimate_after = [](double e3_model) {
    O obs = stability_observer<O>(true);
    const ObserverSignals<double> sig{
        .y = 0.3, .e2 = -0.2, .xd_ddot = 0.1, .b0 = 1.0, .e3_model = e3_model};
    obs.start(sig);
    for (int k = 0; k < 5; ++k) obs.advance(sig, 0.5, 1e-3);
    return obs.estimate(sig);
  };
  EXPECT_EQ(estimate_after(1.0) != estimate_after(-2.0), O::kReadsModelE3);
}

}  // namespace
}  // namespace adrcsm
