#include "adrcsm/controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "support/alloc_counter.hpp"
#include "support/table1_laws.hpp"
#include "support/type_lists.hpp"

using adrcsm_test::g_allocations;

namespace adrcsm {
namespace {

// The paper's plants (method section 1), x1' = x2 + g, x2' = h + b u, with e3 = -(g' + h).
struct Plant {
  enum Kind { kNominal, kMatched, kUnmatched } kind = kNominal;
  double b = 1.0;
  double g(double x1) const { return kind == kUnmatched ? std::sin(x1) : 0.0; }
  double h(double x1, double x2) const {
    return kind == kNominal ? std::sin(x1) + x2 : 10.0 * std::sin(0.5 * x1) + std::cos(x2);
  }
  double g_dot(double x1, double x2) const {
    return kind == kUnmatched ? std::cos(x1) * (x2 + std::sin(x1)) : 0.0;
  }
  double e3(double x1, double x2) const { return -(g_dot(x1, x2) + h(x1, x2)); }
  std::array<double, 2> f(const std::array<double, 2>& x, double u) const {
    return {x[1] + g(x[0]), h(x[0], x[1]) + b * u};
  }
  void rk4(std::array<double, 2>& x, double u, double dt) const {
    auto add = [](const std::array<double, 2>& a, const std::array<double, 2>& k, double c) {
      return std::array<double, 2>{a[0] + c * k[0], a[1] + c * k[1]};
    };
    const auto k1 = f(x, u), k2 = f(add(x, k1, dt / 2), u), k3 = f(add(x, k2, dt / 2), u),
               k4 = f(add(x, k3, dt), u);
    for (int i = 0; i < 2; ++i) x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
};

Reference<double> sine(double t) { return {std::sin(t), std::cos(t), -std::sin(t)}; }

Measurement<double> measure(const Plant& p, const std::array<double, 2>& x) {
  return {x[0], x[1] + p.g(x[0]), p.e3(x[0], x[1])};
}

// One sampled-data closed-loop sample with its pre-update s' (held input).
struct Sample {
  double t, e1, s, s_dot_before, u;
};

template <class Ctl>
std::vector<Sample> run_loop(Ctl& ctl, const Plant& plant, double dt, double duration,
                             std::array<double, 2> x = {0.0, 0.0}) {
  std::vector<Sample> out;
  const int n = static_cast<int>(std::lround(duration / dt));
  double u_prev = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const auto r = sine(t);
    const auto m = measure(plant, x);
    const double e1 = r.xd - m.y, e2 = r.xd_dot - m.y_dot;
    const double s = ctl.params().c1 * e1 + e2;
    const double s_dot = ctl.params().c1 * e2 + r.xd_ddot + m.e3_model - plant.b * u_prev;
    const double u = ctl.update(r, m, dt);
    out.push_back({t, e1, s, s_dot, u});
    plant.rk4(x, u, dt);
    u_prev = u;
  }
  return out;
}

// The band outside which one sample period cannot carry s across the surface:
// sup{|s| : |s| <= 2 T |law(s)|}, found on a grid, plus a margin for the drift of s'.
template <class Law>
double sampling_band(const Law& law, double dt) {
  double band = 0.0;
  for (double s = 1e-6; s < 50.0; s *= 1.001)
    if (s <= 2.0 * dt * std::abs(law(s))) band = s;
  return band + 0.02;
}

template <class Law>
class EveryLawClosedLoop : public ::testing::Test {};
using Laws = adrcsm_test::TypesOf<AllLaws<double>>;
TYPED_TEST_SUITE(EveryLawClosedLoop, Laws);

using adrcsm_test::table1_law;

TYPED_TEST(EveryLawClosedLoop, DrivesTheNominalPlantToTheSurface) {
  const Plant plant{Plant::kNominal};
  const double dt = 1e-3;
  const auto law = table1_law<TypeParam>();
  SlidingModeController ctl({.c1 = 30.0, .b0 = 1.0}, law, ModelObserver<double>{});
  const auto trace = run_loop(ctl, plant, dt, 6.0, {0.5, -1.0});
  const double band = sampling_band(law, dt);
  int checked = 0;
  for (const auto& k : trace) {
    if (std::abs(k.s) > band && k.t > 0.0) {
      EXPECT_LT(k.s * k.s_dot_before, 0.0) << "t = " << k.t << ", s = " << k.s;
      ++checked;
    }
  }
  EXPECT_GT(checked, 0) << "the run started outside the band";
  double worst = 0.0;
  for (const auto& k : trace)
    if (k.t >= 4.0) worst = std::max(worst, std::abs(k.e1));
  // On the surface e1' = -c1 e1 + s: |e1| is bounded by band / c1.
  EXPECT_LT(worst, band / 30.0) << TypeParam::kName;
  EXPECT_EQ(ctl.faults(), 0u);
}

TEST(ClosedForm, DiscreteIdentityHoldsExactlyAlongTheLoop) {
  // With forward-Euler RESO: e3_hat_k = e3_hat_0 + w0 (e2_k - e2_0)
  //                                    + w0 T sum_{j<k} (c1 e2_j - law(s_j)).
  const Plant plant{Plant::kUnmatched};
  const double dt = 1e-3, w0 = 10.0;
  SlidingModeController ctl({.c1 = 10.0, .b0 = 1.0}, Brl<double>({.epsilon = 30, .a = 0.5}),
                            Reso<double>({.omega0 = w0, .e3_hat0 = 0.25}));
  std::array<double, 2> x{0.0, 0.0};
  double sum = 0.0, e2_0 = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double t = k * dt;
    const auto r = sine(t);
    const double u = ctl.update(r, measure(plant, x), dt);
    const auto& st = ctl.state();
    if (k == 0) e2_0 = st.e2;
    const double predicted = 0.25 + w0 * (st.e2 - e2_0) + w0 * dt * sum;
    ASSERT_NEAR(st.e3_hat, predicted, 1e-9 * (1.0 + std::abs(predicted))) << "k = " << k;
    const double u_closed = 10.0 * st.e2 + r.xd_ddot + predicted - ctl.law()(st.s);
    ASSERT_NEAR(u, u_closed, 1e-9 * (1.0 + std::abs(u))) << "k = " << k;
    sum += 10.0 * st.e2 - ctl.law()(st.s);
    plant.rk4(x, u, dt);
  }
}

// Largest |u_observer - u_closed_form| along a loop run with RESO, where the continuous
// closed form (eqs. 33-36 with the constant C) is evaluated on the same samples:
// u = (c1 e2 + xd'' + eps K(s) + w0 s + w0 int_0^t eps K + C) / b0, C = e3_hat(0) - w0 s(0).
template <class Law>
double closed_form_gap(const Law& law, double dt) {
  const Plant plant{Plant::kMatched};
  const double w0 = 10.0, c1 = 10.0;
  SlidingModeController ctl({.c1 = c1, .b0 = 1.0}, law, Reso<double>({.omega0 = w0}));
  std::array<double, 2> x{0.0, 0.0};
  double integral = 0.0, drive_prev = 0.0, C = 0.0, worst = 0.0;
  const int n = static_cast<int>(std::lround(2.0 / dt));
  for (int k = 0; k < n; ++k) {
    const auto r = sine(k * dt);
    const double u = ctl.update(r, measure(plant, x), dt);
    const auto& st = ctl.state();
    const double drive = -law(st.s);  // eps K(s)
    if (k == 0)
      C = st.e3_hat - w0 * st.s;
    else
      integral += 0.5 * dt * (drive + drive_prev);
    drive_prev = drive;
    const double u_closed = c1 * st.e2 + r.xd_ddot + drive + w0 * st.s + w0 * integral + C;
    worst = std::max(worst, std::abs(u - u_closed));
    plant.rk4(x, u, dt);
  }
  return worst;
}

TEST(ClosedForm, ContinuousFormAgreesWithinAGapThatShrinksWithDt) {
  const Sprl<double> sprl({.epsilon = 30, .alpha = 0.5, .delta = 0.5});
  const Brl<double> brl({.epsilon = 30, .a = 0.5});
  for (double dt : {2e-3, 1e-3, 5e-4}) {
    const double gap = closed_form_gap(sprl, dt), half = closed_form_gap(sprl, dt / 2);
    EXPECT_LT(half, 0.6 * gap) << "SPRL dt = " << dt;
    EXPECT_LT(gap, 2000.0 * dt) << "SPRL dt = " << dt;
    EXPECT_LT(closed_form_gap(brl, dt), 2000.0 * dt) << "BRL dt = " << dt;
  }
}

TEST(Saturation, ClampsTheCommandAndFeedsTheAppliedInputToTheObserver) {
  const Plant plant{Plant::kMatched};
  const double dt = 1e-3, u_max = 4.0, w0 = 10.0;
  SlidingModeController ctl({.c1 = 10.0, .b0 = 1.0, .u_max = u_max},
                            Brl<double>({.epsilon = 30, .a = 0.5}), Reso<double>({.omega0 = w0}));
  Reso<double> shadow({.omega0 = w0});
  std::array<double, 2> x{0.0, 0.0};
  int saturated = 0;
  for (int k = 0; k < 3000; ++k) {
    const auto r = sine(k * dt);
    const auto m = measure(plant, x);
    ObserverSignals<double> sig;
    sig.e2 = r.xd_dot - m.y_dot;
    sig.xd_ddot = r.xd_ddot;
    const double expected_hat = shadow.estimate(sig);
    const double u = ctl.update(r, m, dt);
    ASSERT_LE(std::abs(u), u_max);
    ASSERT_DOUBLE_EQ(ctl.state().e3_hat, expected_hat) << "k = " << k;
    if (std::abs(ctl.state().u_unsaturated) > u_max) ++saturated;
    ASSERT_EQ(u, std::clamp(ctl.state().u_unsaturated, -u_max, u_max));
    shadow.advance(sig, u, dt);
    plant.rk4(x, u, dt);
  }
  EXPECT_GT(saturated, 10);
}

TEST(Faults, NonFiniteMeasurementHoldsTheLastCommand) {
  SlidingModeController ctl({.c1 = 10.0}, Brl<double>{}, Reso<double>{});
  const double u0 = ctl.update({1.0, 0.0, 0.0}, {0.0, 0.0}, 1e-3);
  EXPECT_EQ(ctl.faults(), 0u);
  const auto before = ctl.state();
  EXPECT_EQ(ctl.update({1.0, 0.0, 0.0}, {NAN, 0.0}, 1e-3), u0);
  EXPECT_EQ(ctl.update({1.0, 0.0, 0.0}, {0.0, INFINITY}, 1e-3), u0);
  EXPECT_EQ(ctl.faults(), unsigned{kFaultMeasurement});
  EXPECT_EQ(ctl.update({NAN, 0.0, 0.0}, {0.0, 0.0}, 1e-3), u0);
  EXPECT_EQ(ctl.update({1.0, 0.0, 0.0}, {0.0, 0.0}, -1e-3), u0);
  EXPECT_EQ(ctl.faults(), unsigned{kFaultMeasurement | kFaultReference | kFaultSampleTime});
  // The observer was not stepped by the bad samples: it matches a twin that saw only the
  // good one.
  SlidingModeController twin({.c1 = 10.0}, Brl<double>{}, Reso<double>{});
  twin.update({1.0, 0.0, 0.0}, {0.0, 0.0}, 1e-3);
  EXPECT_EQ(ctl.observer().z(), twin.observer().z());
  EXPECT_EQ(ctl.state().u, before.u);
  ctl.clear_faults();
  EXPECT_EQ(ctl.faults(), 0u);
}

TEST(Faults, ModelObserverWithoutAModelValueIsAnEstimateFault) {
  SlidingModeController ctl({.c1 = 10.0}, Crl<double>{}, ModelObserver<double>{});
  EXPECT_EQ(ctl.update({1.0, 0.0, 0.0}, {0.0, 0.0}, 1e-3), 0.0);
  EXPECT_EQ(ctl.faults(), unsigned{kFaultEstimate});
}

TEST(Faults, ZeroSampleTimeHoldsWithoutAFault) {
  SlidingModeController ctl({.c1 = 10.0}, Brl<double>{}, Usde<double>{});
  const double u = ctl.update({1.0, 0.0, 0.0}, {0.0, 0.0}, 1e-3);
  EXPECT_EQ(ctl.update({5.0, 0.0, 0.0}, {0.0, 0.0}, 0.0), u);
  EXPECT_EQ(ctl.faults(), 0u);
}

template <class Ctl>
std::vector<double> drive(Ctl& ctl) {
  const Plant plant{Plant::kUnmatched};
  std::vector<double> u;
  for (const auto& k : run_loop(ctl, plant, 1e-3, 0.5)) u.push_back(k.u);
  return u;
}

TEST(Reset, ReturnsEveryStateToItsInitialValue) {
  auto check = [](auto obs) {
    SlidingModeController ctl({.c1 = 10.0}, Brl<double>({.epsilon = 30}), obs);
    const auto first = drive(ctl);
    ctl.update({NAN, 0, 0}, {0, 0}, 1e-3);
    ctl.reset();
    EXPECT_EQ(ctl.faults(), 0u);
    EXPECT_EQ(drive(ctl), first) << decltype(obs)::kName;
  };
  check(Reso<double>({.omega0 = 10}));
  check(Usde<double>({.k = 0.1}));
  check(Leso<double>({.omega0 = 50}));
  check(NoObserver<double>{});
}

TEST(Leso, OutputOnlyLoopTracksTheUnmatchedPlant) {
  // The controller sees y alone (y_dot is NaN): the LESO supplies x1' and e3.
  const Plant plant{Plant::kUnmatched};
  const double dt = 1e-3;
  SlidingModeController ctl({.c1 = 10.0}, Brl<double>({.epsilon = 30, .a = 0.5}),
                            Leso<double>({.omega0 = 60}));
  std::array<double, 2> x{0.0, 0.0};
  double worst = 0.0;
  for (int k = 0; k < 8000; ++k) {
    const double t = k * dt;
    const double u = ctl.update(sine(t), {x[0]}, dt);
    if (t > 5.0) worst = std::max(worst, std::abs(std::sin(t) - x[0]));
    plant.rk4(x, u, dt);
  }
  EXPECT_EQ(ctl.faults(), 0u);
  EXPECT_LT(worst, 0.02);
}

TEST(Allocation, UpdateNeverAllocates) {
  const Plant plant{Plant::kUnmatched};
  auto count = [&](auto ctl) {
    std::array<double, 2> x{0.0, 0.0};
    const long before = g_allocations.load();
    for (int k = 0; k < 2000; ++k) {
      const double u = ctl.update(sine(k * 1e-3), measure(plant, x), 1e-3);
      plant.rk4(x, u, 1e-3);
    }
    return g_allocations.load() - before;
  };
  EXPECT_EQ(count(SlidingModeController({}, Brl<double>{}, Reso<double>{})), 0);
  EXPECT_EQ(count(SlidingModeController({}, Brl<double>{}, Usde<double>{})), 0);
  EXPECT_EQ(count(SlidingModeController({}, Brl<double>{},
                                        Leso<double>({.method = Discretization::kZeroOrderHold}))),
            0);
  EXPECT_EQ(count(SlidingModeController({}, Crl<double>{}, ModelObserver<double>{})), 0);
  EXPECT_EQ(count(SlidingModeController({}, Dhrl<double>{}, NoObserver<double>{})), 0);
  EXPECT_EQ(count(SlidingModeController({}, SampledSafe(Brl<double>{}), Reso<double>{})), 0);
  EXPECT_EQ(count(SlidingModeController({}, Gao<double>{}, ModelObserver<double>{})), 0);
  // The counter itself works.
  const long before = g_allocations.load();
  std::vector<double> v(10);
  EXPECT_EQ(v.size(), 10u);
  EXPECT_GE(g_allocations.load() - before, 1);
}

}  // namespace
}  // namespace adrcsm

namespace adrcsm {
namespace {

TEST(Command, DividesByB0AndFeedsB0ToTheObserver) {
  // Plant b = b0 = 2: u = (c1 e2 + xd'' + e3_hat - law(s)) / b0 exactly, and the RESO
  // (which reads b0 from the controller) estimates the lumped disturbance unbiased.
  Plant plant{Plant::kMatched};
  plant.b = 2.0;
  const double dt = 1e-3;
  SlidingModeController ctl({.c1 = 10.0, .b0 = 2.0}, Brl<double>({.epsilon = 30, .a = 0.5}),
                            Reso<double>({.omega0 = 40.0}));
  std::array<double, 2> x{0.0, 0.0};
  double worst_estimate = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const auto r = sine(k * dt);
    const auto m = measure(plant, x);
    const double u = ctl.update(r, m, dt);
    const auto& st = ctl.state();
    ASSERT_NEAR(2.0 * u, 10.0 * st.e2 + r.xd_ddot + st.e3_hat - ctl.law()(st.s), 1e-9);
    if (k * dt > 1.0) worst_estimate = std::max(worst_estimate, std::abs(m.e3_model - st.e3_hat));
    plant.rk4(x, u, dt);
  }
  // RESO bound sup|e3'|/w0 with |e3'| <= 5|x1'| + |x2'|: well under 1 on this run.
  EXPECT_LT(worst_estimate, 1.0);
}

TEST(ModelObserver, CancelsTheDisturbanceThatTheLawAloneCannot) {
  // On the matched plant |e3| reaches ~11 while eps B(s) is small near the surface: with
  // e3 from the model the loop tracks; with no observer the error is far larger.
  const Plant plant{Plant::kMatched};
  auto worst = [&](auto obs) {
    SlidingModeController ctl({.c1 = 10.0}, Brl<double>({.epsilon = 5, .a = 0.5}), obs);
    double w = 0.0;
    for (const auto& k : run_loop(ctl, plant, 1e-3, 8.0))
      if (k.t > 4.0) w = std::max(w, std::abs(k.e1));
    return w;
  };
  const double with_model = worst(ModelObserver<double>{});
  const double without = worst(NoObserver<double>{});
  EXPECT_LT(with_model, 1e-3);
  EXPECT_GT(without, 20.0 * with_model);
}

TEST(Faults, AFaultOnTheFirstSampleLeavesTheObserverUnstarted) {
  // DHRL's sinh overflows for a huge s: an estimate fault before any good sample.
  SlidingModeController ctl({.c1 = 10.0}, Dhrl<double>{},
                            Reso<double>({.omega0 = 10.0, .e3_hat0 = 0.5}));
  ctl.update({1000.0, 1.0, 0.0}, {0.0, 0.0}, 1e-3);
  EXPECT_EQ(ctl.faults(), unsigned{kFaultEstimate});
  ctl.clear_faults();
  ctl.update({0.0, 0.3, 0.0}, {0.0, 0.0}, 1e-3);
  EXPECT_EQ(ctl.faults(), 0u);
  EXPECT_DOUBLE_EQ(ctl.state().e3_hat, 0.5);  // e3_hat0, not a state latched by the fault
}

}  // namespace
}  // namespace adrcsm

namespace adrcsm {
namespace {

// --- An extreme but finite sample: the observer's state overflows, and it restarts. -------

// Finite samples, taken at one instant of the loop, that can drive an observer's internal
// state to inf, each with the controller's u_max:
//   xd'' = 1.7e308 (u_max 50): RESO's z' has -w0 xd'', 10 * 1.7e308 = inf (u is saturated,
//     so b0 u does not cancel it);
//   y = DBL_MAX (u_max 50): LESO's l3 (y - z1) = w0^3 DBL_MAX = inf;
//   xd'' = DBL_MAX, then -DBL_MAX (u_max inf): the command cancels USDE's xd''_f in e3_hat,
//     so both commands are finite; the second step's -DBL_MAX - xd''_f overflows.
// Every observer is tried with every glitch; one with a state must restart on one at least.
constexpr double kHuge = 1.7e308;
constexpr double kMax = std::numeric_limits<double>::max();

using Glitch = std::pair<Reference<double>, Measurement<double>>;

struct GlitchKind {
  const char* name;
  double u_max;
  std::vector<Glitch> (*samples)(const Reference<double>& r, const Measurement<double>& m);
};

Glitch with_xdd(Reference<double> r, Measurement<double> m, double xdd) {
  r.xd_ddot = xdd;
  return {r, m};
}
Glitch with_y(Reference<double> r, Measurement<double> m, double y) {
  m.y = y;
  return {r, m};
}

const GlitchKind kGlitches[] = {
    {"xd'' = 1.7e308", 50.0,
     [](const auto& r, const auto& m) { return std::vector{with_xdd(r, m, kHuge)}; }},
    {"y = DBL_MAX", 50.0,
     [](const auto& r, const auto& m) { return std::vector{with_y(r, m, kMax)}; }},
    {"xd'' = DBL_MAX, -DBL_MAX", std::numeric_limits<double>::infinity(),
     [](const auto& r, const auto& m) {
       return std::vector{with_xdd(r, m, kMax), with_xdd(r, m, -kMax)};
     }},
};

// The observer with its default parameters, with a nonzero initial estimate where it takes
// one (a restart must start from it again), and with the ZOH step where it offers one.
template <class Obs>
std::vector<Obs> observer_variants() {
  typename Obs::Params p{};
  std::vector<Obs> out{Obs(p)};
  if constexpr (requires { p.e3_hat0; }) {
    auto q = p;
    q.e3_hat0 = 0.5;
    out.push_back(Obs(q));
  }
  if constexpr (requires { p.method; }) {
    p.method = Discretization::kZeroOrderHold;
    out.push_back(Obs(p));
  }
  return out;
}

template <class Obs>
class ObserverRestart : public ::testing::Test {};
using Observers = adrcsm_test::TypesOf<AllObservers<double>>;
TYPED_TEST_SUITE(ObserverRestart, Observers);

// The signals the controller hands its observer (controller.hpp, evaluate()).
template <class Obs>
ObserverSignals<double> signals_of(const Obs& obs, const Reference<double>& r,
                                   const Measurement<double>& m, double b0) {
  double y_dot = m.y_dot;
  if constexpr (Obs::kEstimatesRate) y_dot = obs.rate_estimate();
  return {m.y, r.xd_dot - y_dot, r.xd_ddot, b0, m.e3_model};
}

TYPED_TEST(ObserverRestart, RestartsFromTheNextSampleAndConvergesAgain) {
  using Obs = TypeParam;
  const Plant plant{Plant::kMatched};
  const double dt = 1e-3;
  for (const Obs& obs : observer_variants<Obs>()) {
    bool restarted = false;
    for (const GlitchKind& glitch : kGlitches) {
      SCOPED_TRACE(glitch.name);
      const ControllerParams<double> p{.c1 = 10.0, .b0 = 1.0, .u_max = glitch.u_max};
      // CRL keeps law(s) finite for any s, so the glitch's command is finite: the only fault
      // left to see is the observer's.
      const Crl<double> law({.epsilon = 30.0});
      SlidingModeController ctl(p, law, obs);
      // The same observer, fed the same good samples and applied commands, never the glitch.
      Obs shadow = obs;
      std::optional<SlidingModeController<Crl<double>, Obs>> fresh;
      std::array<double, 2> x{0.0, 0.0};
      const int glitch_at = 2000, n = 5000;
      for (int k = 0; k < n; ++k) {
        const auto r = sine(k * dt);
        const auto m = measure(plant, x);
        if (k == glitch_at) {
          for (const auto& [gr, gm] : glitch.samples(r, m)) ctl.update(gr, gm, dt);
          // A glitch that leaves a stateful observer finite tests nothing here; a stateless
          // one runs on and must agree with its shadow at once.
          if (ctl.faults() == kFaultNone && Obs::kStates > 0) break;
          if (ctl.faults() != kFaultNone) {
            ASSERT_EQ(ctl.faults(), kFaultObserverRestart) << Obs::kName;
            ASSERT_GT(Obs::kStates, 0u) << Obs::kName << ": a stateless observer restarted";
            restarted = true;
            ctl.clear_faults();
          }
          // Restarted as start() does (or stateless): from here it equals a controller that
          // starts now.
          fresh.emplace(p, law, obs);
        }
        const auto sig = signals_of(shadow, r, m, p.b0);
        const double shadow_hat = shadow.estimate(sig);
        const double u = ctl.update(r, m, dt);
        ASSERT_EQ(ctl.faults(), 0u) << Obs::kName << " k = " << k;
        const double e3_hat = ctl.state().e3_hat;
        ASSERT_TRUE(std::isfinite(e3_hat)) << Obs::kName << " k = " << k;
        if (k < glitch_at) {
          ASSERT_EQ(e3_hat, shadow_hat) << Obs::kName << " k = " << k;
        }
        if (fresh) {
          ASSERT_EQ(u, fresh->update(r, m, dt)) << Obs::kName << " k = " << k;
          ASSERT_EQ(e3_hat, fresh->state().e3_hat) << Obs::kName << " k = " << k;
        }
        // After the restart the observer runs from another initial state on the same inputs;
        // the difference decays with the observer's poles (w0 t = 30, t / k = 30 here).
        // (Right after it the two differ: the check below is not vacuous.)
        if (k == glitch_at && Obs::kStates > 0) {
          EXPECT_GT(std::abs(e3_hat - shadow_hat), 0.1) << Obs::kName;
        }
        if (k == n - 1) {
          EXPECT_NEAR(e3_hat, shadow_hat, 1e-6 * (1.0 + std::abs(shadow_hat))) << Obs::kName;
        }
        shadow.advance(sig, u, dt);
        plant.rk4(x, u, dt);
      }
    }
    EXPECT_EQ(restarted, Obs::kStates > 0) << Obs::kName << ": restarted by one glitch at least";
  }
}

}  // namespace
}  // namespace adrcsm

namespace adrcsm {
namespace {

// --- One bad sample, for every law x observer x precision: the controller recovers. -------
//
// The controller runs on synthetic signals, y = sin t, y' = cos t, xd = 0.5 + sin t (so
// e1 = 0.5 and s = c1 e1 + e2 stays near 5, away from the laws' kinks at s = 0), and one
// sample, or two, is replaced by a glitch: DBL_MAX, -DBL_MAX (FLT_MAX for float), 1.7e308's
// share of the range, NaN or inf in one input, or a bad dt. Its twin never sees the glitch:
// it evaluates the true sample, and its observer is stepped with the command the glitched
// controller applied, as a second observer of the same plant would be. After the glitch
// both observers see the same inputs, and being linear, their difference follows the
// observer's own step without input: it contracts by rho per sample, rho = |1 - p dt|
// (forward Euler) or exp(-p dt) (zero-order hold), p the pole (RESO and LESO omega0, USDE
// 1 / k), with the polynomial 1 + n + n^2 / 2 of LESO's triple pole. The command's
// difference, delta = |u - u_twin| / (1 + |u_twin|), is checked to stay below delta0 = 1e4
// (the glitch's command, up to u_max = 1e6, steps LESO's z2 by u_max dt = 1e3, which c1 = 10
// turns into 1e4) and must then be below the tolerance after N samples, N the least n
// with delta0 rho^n poly(n) <= tol (stateless observers: N = 0, the same command at once).
// A restart happens at the glitch's step or at the next sample (the first whose estimate
// reads the state), so faults are allowed up to the first sample after the glitch, and
// never after it.

template <class T>
struct GlitchSample {
  Reference<T> r;
  Measurement<T> m;
  T dt;
};

template <class T>
GlitchSample<T> true_sample(int k, T dt) {
  const double t = k * static_cast<double>(dt);
  return {
      {static_cast<T>(0.5 + std::sin(t)), static_cast<T>(std::cos(t)),
       static_cast<T>(-std::sin(t))},
      {static_cast<T>(std::sin(t)), static_cast<T>(std::cos(t)), static_cast<T>(std::cos(2.0 * t))},
      dt};
}

// A glitch: which input (0 y, 1 y', 2 xd, 3 xd', 4 xd'', 5 e3_model, 6 dt), and the values
// of its consecutive samples.
template <class T>
struct GlitchSpec {
  int input;
  std::vector<T> values;
};

template <class T>
std::vector<GlitchSpec<T>> glitch_set() {
  constexpr T kMaxT = std::numeric_limits<T>::max();
  constexpr T kInf = std::numeric_limits<T>::infinity();
  constexpr T kNan = std::numeric_limits<T>::quiet_NaN();
  const T huge = static_cast<T>(1.7e308 / std::numeric_limits<double>::max()) * kMaxT;
  std::vector<GlitchSpec<T>> set;
  for (int input = 0; input < 6; ++input)
    for (const T v : {kMaxT, -kMaxT, huge, kNan, kInf, -kInf}) set.push_back({input, {v}});
  set.push_back({4, {kMaxT, -kMaxT}});  // USDE's pair (the filter of xd'' overflows)
  for (const T v : {T(-1e-3), kNan, kInf}) set.push_back({6, {v}});
  return set;
}

template <class T>
GlitchSample<T> glitched(GlitchSample<T> g, int input, T v) {
  switch (input) {
    case 0:
      g.m.y = v;
      break;
    case 1:
      g.m.y_dot = v;
      break;
    case 2:
      g.r.xd = v;
      break;
    case 3:
      g.r.xd_dot = v;
      break;
    case 4:
      g.r.xd_ddot = v;
      break;
    case 5:
      g.m.e3_model = v;
      break;
    default:
      g.dt = v;
      break;
  }
  return g;
}

template <class Obs>
std::vector<Obs> recovery_variants() {
  if constexpr (Obs::kStates == 0) {
    return {Obs{}};
  } else {
    typename Obs::Params zoh{};
    zoh.method = Discretization::kZeroOrderHold;
    return {Obs{}, Obs(zoh)};
  }
}

// The samples after which the command's difference from the twin's is below tol (above).
template <class Obs>
int recovery_samples(const Obs& obs, double dt, double delta0, double tol) {
  if constexpr (Obs::kStates == 0) {
    return 0;
  } else {
    double pole = 0.0;
    if constexpr (requires { obs.params().omega0; }) {
      pole = static_cast<double>(obs.params().omega0);
    } else {
      pole = 1.0 / static_cast<double>(obs.params().k);
    }
    const double rho = obs.params().method == Discretization::kZeroOrderHold
                           ? std::exp(-pole * dt)
                           : std::abs(1.0 - pole * dt);
    for (int n = 0;; ++n) {
      const double nd = static_cast<double>(n);
      const double poly = Obs::kEstimatesRate ? 1.0 + nd + nd * nd / 2.0 : 1.0;
      if (delta0 * std::pow(rho, nd) * poly <= tol) return n;
    }
  }
}

struct RecoveryTally {
  int cases = 0;
  int restarted = 0;  // cases whose observer restarted
  int disturbed = 0;  // cases whose command, after the glitch, first differed beyond tol
};

template <class Law, class Obs>
void check_recovery(const Law& law, const Obs& obs, typename Law::Scalar u_max,
                    RecoveryTally& tally) {
  using T = typename Law::Scalar;
  constexpr bool kFloat = std::is_same_v<T, float>;
  // Tolerance: both controllers compute in T, with states that differ; 1e-3 in float covers
  // its rounding (6e-8) amplified by LESO's gains (w0^3 dt = 125).
  const double tol = kFloat ? 1e-3 : 1e-7;
  const double delta0 = 1e4;
  const T dt = T(1e-3);
  const int n_rec = recovery_samples(obs, static_cast<double>(dt), delta0, tol);
  const ControllerParams<T> p{.c1 = T(10), .b0 = T(1), .u_max = u_max};
  const int k0 = 200;
  for (const auto& spec : glitch_set<T>()) {
    ++tally.cases;
    SlidingModeController ctl(p, law, obs);
    SlidingModeController twin(p, law, obs);
    const int k_end = k0 + static_cast<int>(spec.values.size()) - 1;
    const int n = k_end + n_rec + 20;
    bool restarted = false;
    double worst_before_n = 0.0;
    for (int k = 0; k < n; ++k) {
      const GlitchSample<T> g = true_sample(k, dt);
      const auto tw = twin.evaluate(g.r, g.m, g.dt);
      ASSERT_EQ(tw.fault, kFaultNone) << k;
      T u = T(0);
      if (k >= k0 && k <= k_end) {
        const auto bad = glitched(g, spec.input, spec.values[static_cast<std::size_t>(k - k0)]);
        u = ctl.update(bad.r, bad.m, bad.dt);
        twin.observer().advance(tw.signals, tw.state.u, g.dt);  // the twin never saw it
      } else {
        u = ctl.update(g.r, g.m, g.dt);
        twin.observer().advance(tw.signals, u, g.dt);
      }
      auto where = [&] {
        return std::string(Law::kName) + " x " + Obs::kName + (kFloat ? " float" : " double") +
               " u_max " + std::to_string(static_cast<double>(u_max)) + ", input " +
               std::to_string(spec.input) + " = " +
               std::to_string(static_cast<double>(spec.values[0])) + ", k = " + std::to_string(k);
      };
      ASSERT_TRUE(std::isfinite(u)) << where();
      if (k < k0) {
        ASSERT_EQ(u, tw.state.u) << where();
        ASSERT_EQ(ctl.faults(), 0u) << where();
        continue;
      }
      if ((ctl.faults() & kFaultObserverRestart) != 0u) restarted = true;
      if (k <= k_end + 1) {
        ctl.clear_faults();
        if (k == k_end) continue;
      }
      if (k > k_end + 1) {
        ASSERT_EQ(ctl.faults(), 0u) << where();
      }
      if (k <= k_end) continue;
      const double delta = std::abs(static_cast<double>(u) - static_cast<double>(tw.state.u)) /
                           (1.0 + std::abs(static_cast<double>(tw.state.u)));
      if (k == k_end + 1 && delta > tol) ++tally.disturbed;
      if (k <= k_end + n_rec) {
        worst_before_n = std::max(worst_before_n, delta);
        ASSERT_LE(delta, delta0) << where();
      } else {
        ASSERT_LE(delta, tol) << where() << " (N = " << n_rec << ", worst before " << worst_before_n
                              << ")";
      }
    }
    if (restarted) ++tally.restarted;
  }
}

template <class Law>
class EveryLawRecovers : public ::testing::Test {};
TYPED_TEST_SUITE(EveryLawRecovers, adrcsm_test::LawsInBothPrecisions);

TYPED_TEST(EveryLawRecovers, FromAnExtremeSampleInEveryInputWithEveryObserver) {
  using Law = TypeParam;
  using T = typename Law::Scalar;
  RecoveryTally tally;
  int variants = 0;
  for (const T u_max : {std::numeric_limits<T>::infinity(), T(1e6)}) {
    for_each_type(AllObservers<T>{}, [&](auto tag) {
      using Obs = typename decltype(tag)::type;
      for (const Obs& obs : recovery_variants<Obs>()) {
        check_recovery(Law{}, obs, u_max, tally);
        ++variants;
      }
    });
  }
  // Every glitch of glitch_set (40) for every observer variant at both saturations, none
  // skipped; some restart the observer, some leave the command off the twin's after it.
  EXPECT_EQ(tally.cases, static_cast<int>(glitch_set<T>().size()) * variants);
  EXPECT_EQ(glitch_set<T>().size(), 40u);
  EXPECT_GT(tally.restarted, 0);
  EXPECT_GT(tally.disturbed, 0);
}

}  // namespace
}  // namespace adrcsm
