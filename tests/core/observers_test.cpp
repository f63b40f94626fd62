#include "adrcsm/observers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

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
// `python3 scripts/leso_zoh_reference.py` printed the rows below (b0 = 1.5), omega0 in
// {1, 50, 100, 500, 5000} and dt in {1e-4, 1e-3, 1e-2}.
struct ZohReference {
  double omega0, dt;
  double phi[9];    // row-major
  double gamma[6];  // row-major, columns (u, y)
};
constexpr ZohReference kZohReference[] = {
    {1.0,
     0.0001,
     {9.99700029998333395817e-1, 9.99850009999583393740e-5, 4.99950002499916716665e-9,
      -2.99960002499900017289e-4, 9.99999985001333270835e-1, 9.99999995000333368755e-5,
      -9.99850009999583393740e-5, -4.99950002499916716665e-9, 9.99999999999833345833e-1},
     {7.49925003749875074997e-9, 2.99970001666604182790e-4, 1.49999999250050005313e-4,
      2.99960002499900017289e-4, -2.49981250749979203051e-13, 9.99850009999583393740e-5}},
    {1.0,
     0.001,
     {9.97002998333958158310e-1, 9.98500999583458324927e-4, 4.99500249916687516620e-7,
      -2.99600249900029166230e-3, 9.99998501332708533285e-1, 9.99999500333208387476e-4,
      -9.98500999583458324927e-4, -4.99500249916687516620e-7, 9.99999999833458283347e-1},
     {7.49250374875031274929e-7, 2.99700166604184169011e-3, 1.49999925049981258121e-3,
      2.99600249900029166230e-3, -2.49812574979171145768e-10, 9.98500999583458324927e-4}},
    {1.0,
     0.01,
     {9.70298339565872150293e-1, 9.85099584580422233504e-3, 4.95024916874584047293e-5,
      -2.96024900291001254099e-2, 9.99851327103284817298e-1, 9.99950332086659754923e-3,
      -9.85099584580422233504e-3, -4.95024916874584047293e-5, 9.99999834578347192512e-1},
     {7.42537375311876070940e-5, 2.97016604341278497070e-2, 1.49992549812998963238e-2,
      2.96024900291001254099e-2, -2.48132479211231529859e-7, 9.85099584580422233504e-3}},
    {50.0,
     0.0001,
     {9.85074792056745398036e-1, 9.92524947994700654776e-5, 4.97506239596341204240e-9,
      -7.45015593795520917587e-1, 9.99962666276665907858e-1, 9.99987541588645772839e-5,
      -1.24065618499337581847e+1, -6.21882799495426505300e-4, 9.99999979244635633448e-1},
     {7.46259359394511806360e-9, 1.49252079432546019637e-2, 1.49998131238296865926e-4,
      7.45015593795520917587e-1, -3.11330465498276385085e-8, 1.24065618499337581847e+1}},
    {50.0,
     0.001,
     {8.57295518831268497871e-1, 9.27448688888196176710e-4, 4.75614712250357023852e-7,
      -7.01531700569276595331e+0, 9.96412822164497924377e-1, 9.98790895725749730288e-4,
      -1.15931086111024522089e+2, -5.94518390312946279815e-2, 9.99979932506375602056e-1},
     {7.13422068375535535778e-7, 1.42704481168731502129e-1, 1.49818634358862459543e-3,
      7.01531700569276595331e+0, -3.01012404365969158151e-5, 1.15931086111024522089e+2}},
    {50.0,
     0.01,
     {7.58163324640791676919e-2, 4.54897994784475069281e-3, 3.03265329856316721271e-5,
      -3.79081662320395892120e+1, 7.58163324640791771614e-1, 9.09795989568950151188e-3,
      -5.68622493480593836601e+2, -3.79081662320395901589e+0, 9.85612322033029312567e-1},
     {4.54897994784475081907e-5, 9.24183667535920832308e-1, 1.36469398435342522678e-2,
      3.79081662320395892120e+1, -2.15815169504560311494e-2, 5.68622493480593836601e+2}},
    {100.0,
     0.0001,
     {9.70298339565872149496e-1, 9.85099584580422259804e-5, 4.95024916874584073995e-9,
      -2.96024900291001262015e+0, 9.99851327103284817290e-1, 9.99950332086659782024e-5,
      -9.85099584580422259804e+1, -4.95024916874584073995e-3, 9.99999834578347192512e-1},
     {7.42537375311876110992e-9, 2.97016604341278505040e-2, 1.49992549812998967304e-4,
      2.96024900291001262015e+0, -2.48132479211231549985e-7, 9.85099584580422259804e+1}},
    {100.0,
     0.001,
     {7.28394121518947451302e-1, 8.59595547134161609669e-4, 4.52418709017979804476e-7,
      -2.62402851230428280945e+1, 9.86272785659195934203e-1, 9.95321159839555551012e-4,
      -8.59595547134161609669e+2, -4.52418709017979804476e-1, 9.99845346929735328337e-1},
     {6.78628063526969706714e-7, 2.71605878481052548698e-1, 1.49298173975933332652e-3,
      2.62402851230428280945e+1, -2.31979605397007494384e-4, 8.59595547134161609669e+2}},
    {100.0,
     0.01,
     {-1.83939720585721164627e-1, 1.83939720585721156969e-3, 1.83939720585721164627e-5,
      -7.35758882342884635533e+1, 3.67879441171442306279e-1, 7.35758882342884650849e-3,
      -1.83939720585721156969e+3, -1.83939720585721164627e+1, 9.19698602928605800160e-1},
     {2.75909580878581746940e-5, 1.18393972058572116463e+0, 1.10363832351432697627e-2,
      7.35758882342884635533e+1, -1.20452095607091299760e-1, 1.83939720585721156969e+3}},
    {500.0,
     0.0001,
     {8.57295518831268494195e-1, 9.27448688888196199947e-5, 4.75614712250357048991e-9,
      -7.01531700569276613073e+1, 9.96412822164497924187e-1, 9.98790895725749757296e-5,
      -1.15931086111024524993e+4, -5.94518390312946311238e-1, 9.99979932506375602055e-1},
     {7.13422068375535573486e-9, 1.42704481168731505805e-1, 1.49818634358862463594e-4,
      7.01531700569276613073e+1, -3.01012404365969182323e-5, 1.15931086111024524993e+4}},
    {500.0,
     0.001,
     {7.58163324640791676919e-2, 4.54897994784475069281e-4, 3.03265329856316721271e-7,
      -3.79081662320395892120e+2, 7.58163324640791771614e-1, 9.09795989568950151188e-4,
      -5.68622493480593836601e+4, -3.79081662320395901589e+1, 9.85612322033029312567e-1},
     {4.54897994784475081907e-7, 9.24183667535920832308e-1, 1.36469398435342522678e-3,
      3.79081662320395892120e+2, -2.15815169504560311494e-2, 5.68622493480593836601e+4}},
    {500.0,
     0.01,
     {2.35828144967991344876e-2, -1.01069204986282001540e-4, 3.36897349954273333793e-7,
      3.36897349954273344312e+1, -1.28020992982623867823e-1, 4.04276819945127999148e-4,
      1.26336506232852501925e+4, -4.21121687442841667241e+1, 1.24652019483081132521e-1},
     {5.05346024931410000689e-7, 9.76417185503200865512e-1, 6.06415229917691998723e-4,
      -3.36897349954273344312e+1, -1.31302197077537830122e+0, -1.26336506232852501925e+4}},
    {5000.0,
     0.0001,
     {7.58163324640791543343e-2, 4.54897994784475071336e-5, 3.03265329856316733601e-9,
      -3.79081662320395895202e+3, 7.58163324640791761338e-1, 9.09795989568950171738e-5,
      -5.68622493480593839170e+6, -3.79081662320395917002e+2, 9.85612322033029311540e-1},
     {4.54897994784475100402e-9, 9.24183667535920845666e-1, 1.36469398435342525761e-4,
      3.79081662320395895202e+3, -2.15815169504560326907e-2, 5.68622493480593839170e+6}},
    {5000.0,
     0.001,
     {2.35828144967991344876e-2, -1.01069204986282001540e-5, 3.36897349954273333793e-9,
      3.36897349954273344312e+2, -1.28020992982623867823e-1, 4.04276819945127999148e-5,
      1.26336506232852501925e+6, -4.21121687442841667241e+2, 1.24652019483081132521e-1},
     {5.05346024931410000689e-9, 9.76417185503200865512e-1, 6.06415229917691998723e-5,
      -3.36897349954273344312e+2, -1.31302197077537830122e+0, -1.26336506232852501925e+6}},
    {5000.0,
     0.01,
     {2.21999107500646715397e-19, -4.62899963511339805796e-23, 9.64374923981957927905e-27,
      2.26628107135760113359e-15, -4.72350837766362993296e-19, 9.83662422461597086061e-23,
      5.78624954389174757245e-12, -1.20546865497744740988e-15, 2.50930355220105452632e-19},
     {1.44656238597293689186e-26, 9.99999999999999999778e-1, 1.47549363369239562909e-22,
      -2.26628107135760113359e-15, -1.49999999999999999962e+0, -5.78624954389174757245e-12}},
};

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
  for (const auto& ref : kZohReference) {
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
