// The controller of order N: its surface (the bandwidth form's polynomial, Routh's test against
// the Hurwitz conditions of degrees 2 to 4), N = 2 bit for bit the paper's controller with
// every observer and a sampled-safe law, a third-order DC motor tracked with LESO of order 4
// and with RESO on measured rates, a first-order plant, and the faults.
#include "adrcsm/controller_n.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "adrcsm/observers/leso_n.hpp"

namespace adrcsm {
namespace {

TEST(SurfaceN, BandwidthFormIsTheBinomialPolynomial) {
  auto check = [](auto surface, int order, double lambda) {
    for (const double q : {-2.5, 0.0, 1.5, 7.0}) {
      double p = 1.0;  // q^(n-1) + c_(n-2) q^(n-2) + ... + c_0, by Horner
      for (int k = order - 2; k >= 0; --k) p = p * q + surface.coefficients[std::size_t(k)];
      EXPECT_NEAR(p, std::pow(q + lambda, order - 1),
                  1e-12 * std::pow(std::abs(q) + lambda, order - 1))
          << "order " << order << " q " << q;
    }
    EXPECT_FALSE(surface.validate());
  };
  check(SurfaceN<double, 1>::from_bandwidth(4.0), 1, 4.0);
  check(SurfaceN<double, 2>::from_bandwidth(4.0), 2, 4.0);
  check(SurfaceN<double, 3>::from_bandwidth(4.0), 3, 4.0);
  check(SurfaceN<double, 4>::from_bandwidth(4.0), 4, 4.0);
  check(SurfaceN<double, 6>::from_bandwidth(4.0), 6, 4.0);
}

TEST(SurfaceN, OrderTwoIsThePapersSurfaceBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(-50.0, 50.0);
  for (int i = 0; i < 1000; ++i) {
    const double c1 = std::abs(d(rng)), e1 = d(rng), e2 = d(rng);
    const SurfaceN<double, 2> s{{c1}};
    EXPECT_EQ(std::bit_cast<std::uint64_t>(s({e1, e2})),
              std::bit_cast<std::uint64_t>(SlidingSurface<double>{c1}(e1, e2)));
  }
}

// Routh's first column against the Hurwitz conditions written out (Lienard-Chipart):
// degree 2: a1, a0 > 0; degree 3: a2, a0 > 0 and a2 a1 > a0; degree 4: a3, a1, a0 > 0,
// a2 > 0 and a3 a2 a1 > a1^2 + a3^2 a0.
TEST(SurfaceN, RouthsTestIsTheHurwitzConditions) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> d(-1.0, 6.0);
  int stable = 0, unstable = 0;
  for (int i = 0; i < 4000; ++i) {
    const double a0 = d(rng), a1 = d(rng), a2 = d(rng), a3 = d(rng);
    const bool h2 = a1 > 0 && a0 > 0;
    const bool h3 = a2 > 0 && a0 > 0 && a1 > 0 && a2 * a1 > a0;
    const bool h4 = a3 > 0 && a2 > 0 && a1 > 0 && a0 > 0 && a3 * a2 * a1 > a1 * a1 + a3 * a3 * a0;
    const SurfaceN<double, 3> s2{{a0, a1}};
    const SurfaceN<double, 4> s3{{a0, a1, a2}};
    const SurfaceN<double, 5> s4{{a0, a1, a2, a3}};
    EXPECT_EQ(!s2.validate(), h2);
    EXPECT_EQ(!s3.validate(), h3);
    EXPECT_EQ(!s4.validate(), h4) << a0 << " " << a1 << " " << a2 << " " << a3;
    (h4 ? stable : unstable)++;
  }
  EXPECT_GT(stable, 100);  // the draw covers both sides
  EXPECT_GT(unstable, 100);
}

TEST(SurfaceN, RouthsTestAtItsEdges) {
  // Degree 1: q + c_0, Hurwitz for c_0 > 0 alone.
  EXPECT_FALSE((SurfaceN<double, 2>{{1e-300}}.validate()));
  EXPECT_TRUE((SurfaceN<double, 2>{{0.0}}.validate()));
  EXPECT_TRUE((SurfaceN<double, 2>{{-0.0}}.validate()));
  // Roots on the imaginary axis put a zero in the first column: (q + 1)(q^2 + 1) and
  // (q^2 + 1)^2.
  EXPECT_TRUE((SurfaceN<double, 4>{{1.0, 1.0, 1.0}}.validate()));
  EXPECT_TRUE((SurfaceN<double, 5>{{1.0, 0.0, 2.0, 0.0}}.validate()));
  // Degree 5: (q + 1)^5, and (q + 1)^3 (q^2 - q + 1) = q^5 + 2 q^4 + q^3 + 2 q^2 + 2 q + 1
  // (two roots at 1/2 +- i sqrt(3)/2).
  EXPECT_FALSE((SurfaceN<double, 6>{{1.0, 5.0, 10.0, 10.0, 5.0}}.validate()));
  EXPECT_TRUE((SurfaceN<double, 6>{{1.0, 2.0, 2.0, 1.0, 2.0}}.validate()));
  // Large bandwidths: products of coefficients would overflow, the ratios do not.
  EXPECT_FALSE((SurfaceN<float, 6>::from_bandwidth(1e6f).validate()));
  EXPECT_FALSE((SurfaceN<float, 5>::from_bandwidth(1e8f).validate()));
  EXPECT_FALSE((SurfaceN<double, 6>::from_bandwidth(1e60).validate()));
}

TEST(SurfaceN, BadSurfacesAndGainsNameTheirKey) {
  // q^3 + 0.1 q^2 + 0.5 q + 1: Routh's column 1, 0.1, 0.5 - 1 / 0.1 = -9.5, 1.
  EXPECT_EQ(to_string(ControllerNParams<double, 4>{.surface = {{1.0, 0.5, 0.1}}}.validate()),
            "surface: Routh column of the coefficients = -9.5 is outside the allowed range (0, "
            "inf), every entry, for a Hurwitz p(q) = q^(n-1) + c_(n-2) q^(n-2) + ... + c_0");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(to_string(ControllerNParams<double, 3>{.surface = {{1.0, nan}}}.validate()),
            "surface: c_1 = nan is outside the allowed range (-inf, inf), finite");
  EXPECT_EQ(to_string(ControllerNParams<double, 3>{.b0 = 0.0}.validate()),
            "controller: b0 = 0 is outside the allowed range (-inf, 0) or (0, inf)");
  EXPECT_EQ(to_string(ControllerNParams<double, 1>{.u_max = -1.0}.validate()),
            "controller: u_max = -1 is outside the allowed range (0, inf]");
  EXPECT_THROW((SlidingModeControllerN<Crl<double>, Reso<double>, 2>(
                   {.surface = {{-3.0}}}, Crl<double>(), Reso<double>())),
               std::invalid_argument);
}

// The paper's unmatched plant x1' = x2 + sin x1, x2' = 10 sin(x1 / 2) + cos x2 + b u.
struct Unmatched {
  double b = 1.2;
  std::array<double, 2> f(const std::array<double, 2>& x, double u) const {
    return {x[1] + std::sin(x[0]), 10.0 * std::sin(0.5 * x[0]) + std::cos(x[1]) + b * u};
  }
  double e3(const std::array<double, 2>& x) const {
    return -(std::cos(x[0]) * (x[1] + std::sin(x[0])) + 10.0 * std::sin(0.5 * x[0]) +
             std::cos(x[1]));
  }
};

template <std::size_t M, class F>
void rk4(std::array<double, M>& x, double dt, F&& f) {
  auto add = [&](const std::array<double, M>& k, double c) {
    auto y = x;
    for (std::size_t i = 0; i < M; ++i) y[i] += c * k[i];
    return y;
  };
  const auto k1 = f(x), k2 = f(add(k1, dt / 2)), k3 = f(add(k2, dt / 2)), k4 = f(add(k3, dt));
  for (std::size_t i = 0; i < M; ++i) x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

// Both controllers in one loop each, 3000 samples of 1 ms on the unmatched plant: every
// command, s and e3_hat equal to the bit.
template <class Law, class Obs>
void order_two_is_the_paper(const Law& law, const Obs& obs) {
  const Unmatched plant;
  SlidingModeController paper({.c1 = 8.0, .b0 = 1.0, .u_max = 60.0}, law, obs);
  SlidingModeControllerN<Law, Obs, 2> general({.surface = {{8.0}}, .b0 = 1.0, .u_max = 60.0}, law,
                                              obs);
  std::array<double, 2> xa{0.3, 0.0}, xb = xa;
  const double dt = 1e-3;
  auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    const Reference<double> r{std::sin(t), std::cos(t), -std::sin(t)};
    const double ua = paper.update(r, {xa[0], xa[1] + std::sin(xa[0]), plant.e3(xa)}, dt);
    const double ub = general.update(
        {{r.xd, r.xd_dot, r.xd_ddot}},
        {.y = xb[0], .rates = {xb[1] + std::sin(xb[0])}, .e3_model = plant.e3(xb)}, dt);
    ASSERT_EQ(bits(ua), bits(ub)) << Obs::kName << " sample " << k;
    ASSERT_EQ(bits(paper.state().s), bits(general.state().s));
    ASSERT_EQ(bits(paper.state().e3_hat), bits(general.state().e3_hat));
    rk4(xa, dt, [&](const auto& x) { return plant.f(x, ua); });
    rk4(xb, dt, [&](const auto& x) { return plant.f(x, ub); });
  }
  EXPECT_EQ(paper.faults(), general.faults());
}

TEST(SlidingModeControllerN, OrderTwoIsThePapersControllerBitForBit) {
  const Brl<double> brl({.epsilon = 30.0, .a = 0.5});
  const SampledSafe<Brl<double>> safe(brl);
  for (const auto method : {Discretization::kForwardEuler, Discretization::kZeroOrderHold}) {
    order_two_is_the_paper(brl, Reso<double>({.omega0 = 40.0, .method = method}));
    order_two_is_the_paper(safe, Reso<double>({.omega0 = 40.0, .method = method}));
    order_two_is_the_paper(brl, Usde<double>({.k = 0.05, .method = method}));
    order_two_is_the_paper(safe, Leso<double>({.omega0 = 120.0, .method = method}));
  }
  order_two_is_the_paper(brl, NoObserver<double>());
  order_two_is_the_paper(Sprl<double>(), ModelObserver<double>());
}

// A DC motor with its current: theta' = w, J w' = Kt i - B w - load, L i' = -R i - Ke w + u.
// theta''' = Kt / (J L) u + ..., order 3 with b = Kt / (J L) = 500 rad/(V s^3).
struct DcMotor {
  double J = 0.01, B = 0.001, Kt = 0.05, Ke = 0.05, R = 1.0, L = 0.01;
  double load(double t) const { return t >= 1.0 ? 0.02 : 0.0; }  // N m from t = 1 s
  double b() const { return Kt / (J * L); }
  std::array<double, 3> f(const std::array<double, 3>& x, double u, double t) const {
    return {x[1], (Kt * x[2] - B * x[1] - load(t)) / J, (-R * x[2] - Ke * x[1] + u) / L};
  }
};

ReferenceN<double, 3> sine3(double t) {
  return {{std::sin(2 * t), 2 * std::cos(2 * t), -4 * std::sin(2 * t), -8 * std::cos(2 * t)}};
}

struct Tracking {
  double max_e = 0, max_s = 0;  // over the last second
};

// 3 s at 1 ms with the load step at 1 s; measured rates theta' and theta'' when the observer
// reads them.
template <class Obs>
Tracking track_motor(const Obs& obs, double lambda) {
  const DcMotor motor;
  SlidingModeControllerN<Sprl<double>, Obs, 3> ctl(
      {.surface = SurfaceN<double, 3>::from_bandwidth(lambda), .b0 = motor.b(), .u_max = 48.0},
      Sprl<double>({.epsilon = 20.0}), obs);
  std::array<double, 3> x{0.2, 0.0, 0.0};
  const double dt = 1e-3;
  Tracking out;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    const auto dx = motor.f(x, 0.0, t);
    const double u = ctl.update(sine3(t), {.y = x[0], .rates = {x[1], dx[1]}}, dt);
    EXPECT_EQ(ctl.faults(), kFaultNone);
    if (t >= 2.0) {
      out.max_e = std::max(out.max_e, std::abs(ctl.state().errors[0]));
      out.max_s = std::max(out.max_s, std::abs(ctl.state().s));
    }
    for (int j = 0; j < 10; ++j)
      rk4(x, dt / 10, [&](const auto& y) { return motor.f(y, u, t + j * dt / 10); });
  }
  return out;
}

TEST(SlidingModeControllerN, TracksAThirdOrderMotorThroughALoadStep) {
  const double lambda = 25.0;
  for (const auto method : {Discretization::kForwardEuler, Discretization::kZeroOrderHold}) {
    // RESO reads the measured theta' and theta'', so e^(k) are the true errors' and on the
    // surface e = s / (p + lambda)^2, a filter of gain 1 / lambda^2: once the start has
    // decayed, |e| <= max|s| / lambda^2 (with room for the samples between the maxima).
    const Tracking reso = track_motor(Reso<double>({.omega0 = 150.0, .method = method}), lambda);
    EXPECT_LE(reso.max_e, 1.2 * reso.max_s / (lambda * lambda));
    EXPECT_LT(reso.max_e, 1e-3);  // 1 mrad while the reference moves 2 rad/s and the load steps
  }
  // LESO of order 4 estimates theta', theta'' and f from theta alone. (Its zero-order hold,
  // with y held over the sample, tracks worse in this loop than forward Euler: 0.04 rad at
  // omega0 = 100, unstable at 300, as LESO of order 3 degrades at order 2: docs/maths.md.)
  const Tracking leso = track_motor(LesoN<double, 3>({.omega0 = 500.0}), lambda);
  EXPECT_LT(leso.max_e, 1e-3);
  // A faster observer tracks closer.
  EXPECT_LT(leso.max_e, track_motor(LesoN<double, 3>({.omega0 = 200.0}), lambda).max_e);
}

// y' = -2 y + 3 u + 1/2: order 1, s = e, u = (xd' + e3_hat - law(s)) / b0. RESO's error
// obeys |e3 - e3_hat| <= sup|e3'| / omega0 after its start (reso.hpp) with e3' = 2 y', and
// in steady state s' = law(s) + (e3 - e3_hat) holds s where |law(s)| is at most that; with
// no observer |law(s)| meets all of e3 = 2 y - 1/2 instead.
struct OrderOneRun {
  double worst_law = 0.0, max_rate = 0.0;  // over the last second
};

template <class Obs>
OrderOneRun order_one(const Sprl<double>& law, const Obs& obs) {
  SlidingModeControllerN<Sprl<double>, Obs, 1> ctl({.surface = {}, .b0 = 3.0}, law, obs);
  OrderOneRun out;
  double y = 1.0;
  const double dt = 1e-3;
  auto rate = [](double v, double u) { return -2 * v + 3 * u + 0.5; };
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    const double u = ctl.update({{std::sin(t), std::cos(t)}}, {.y = y}, dt);
    EXPECT_EQ(ctl.state().s, ctl.state().errors[0]);
    if (t >= 2.0) {
      out.worst_law = std::max(out.worst_law, std::abs(law(ctl.state().s)));
      out.max_rate = std::max(out.max_rate, std::abs(rate(y, u)));
    }
    std::array<double, 1> x{y};
    rk4(x, dt, [&](const auto& v) { return std::array<double, 1>{rate(v[0], u)}; });
    y = x[0];
  }
  return out;
}

TEST(SlidingModeControllerN, OrderOneTracksWithRateFreeObservers) {
  const double w0 = 50.0;
  const Sprl<double> law({.epsilon = 10.0});
  const OrderOneRun reso = order_one(law, Reso<double>({.omega0 = w0}));
  EXPECT_LE(reso.worst_law, 1.1 * 2.0 * reso.max_rate / w0);
  const OrderOneRun none = order_one(law, NoObserver<double>());
  EXPECT_GT(none.worst_law, 10.0 * reso.worst_law);  // e3 reaches 2 sin - 1/2 there
}

TEST(SlidingModeControllerN, BadSamplesHoldTheCommandAndSetTheirFault) {
  SlidingModeControllerN<Sprl<float>, Reso<float>, 3> ctl(
      {.surface = SurfaceN<float, 3>::from_bandwidth(10.0f), .b0 = 2.0f}, Sprl<float>(),
      Reso<float>());
  const ReferenceN<float, 3> r{{1.0f, 0.0f, 0.0f, 0.0f}};
  const float u0 = ctl.update(r, {.y = 0.0f, .rates = {0.0f, 0.0f}}, 1e-3f);
  EXPECT_NE(u0, 0.0f);
  EXPECT_EQ(ctl.update(r, {.y = 0.0f, .rates = {0.0f, NAN}}, 1e-3f), u0);
  EXPECT_EQ(ctl.faults(), kFaultMeasurement);
  ctl.clear_faults();
  EXPECT_EQ(ctl.update({{1.0f, 0.0f, 0.0f, INFINITY}}, {.y = 0.0f, .rates = {0.0f, 0.0f}}, 1e-3f),
            u0);
  EXPECT_EQ(ctl.faults(), kFaultReference);
  // An observer that estimates the rates ignores the measured ones.
  SlidingModeControllerN<Sprl<float>, LesoN<float, 3>, 3> estimating(
      {.surface = SurfaceN<float, 3>::from_bandwidth(10.0f), .b0 = 2.0f}, Sprl<float>(),
      LesoN<float, 3>());
  estimating.update(r, {.y = 0.0f}, 1e-3f);
  EXPECT_EQ(estimating.faults(), kFaultNone);
  EXPECT_EQ(estimating.update(r, {.y = 0.0f}, -1.0f), estimating.state().u);
  EXPECT_EQ(estimating.faults(), kFaultSampleTime);
}

}  // namespace
}  // namespace adrcsm
