// The sensor, actuator and disturbance layer (sim/instruments.hpp): each part against its
// definition, computed here independently; noise against its distribution; the layer with
// every part off against the bare plant, bit for bit.
#include "sim/instruments.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "adrcsm/adrcsm.hpp"
#include "sim/any_controller.hpp"
#include "sim/paper_plants.hpp"
#include "sim/random.hpp"
#include "sim/simulate.hpp"

namespace adrcsm::sim {
namespace {

constexpr double kT = 1e-3;

// The true output and rate at sample k of the test signal: y = sin(3 t) + t / 7.
double true_y(long k) {
  const double t = kT * static_cast<double>(k);
  return std::sin(3.0 * t) + t / 7.0;
}
double true_rate(long k) { return 3.0 * std::cos(3.0 * kT * static_cast<double>(k)) + 1.0 / 7.0; }

// What the layer reports for samples 0 .. n-1 of the test signal on one channel.
struct Readings {
  std::vector<double> y, y_dot, x1;
};
Readings read(const InstrumentsSpec& spec, long n, std::uint64_t seed = 1, int channel = 0) {
  Instruments io(spec, 2, kT, seed);
  Readings out;
  for (long k = 0; k < n; ++k) {
    ChannelSample cs;
    cs.x1 = cs.y = true_y(k);
    cs.x1_dot = cs.y_dot = true_rate(k);
    io.measure(channel, kT * static_cast<double>(k), cs);
    out.y.push_back(cs.y);
    out.y_dot.push_back(cs.y_dot);
    out.x1.push_back(cs.x1);
  }
  return out;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
}

// --- Sensors ----------------------------------------------------------------------------

TEST(Sensor, QuantisationRoundsToTheStepExactly) {
  InstrumentsSpec spec;
  spec.y.quantization = 0.01;
  spec.y.bias = 0.003;
  const Readings r = read(spec, 2000);
  for (long k = 0; k < 2000; ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_EQ(r.y[i], 0.01 * std::round((true_y(k) + 0.003) / 0.01)) << k;
    EXPECT_EQ(r.y_dot[i], true_rate(k));  // the rate sensor is another sensor
    EXPECT_EQ(r.x1[i], true_y(k));        // the truth is untouched
  }
  // An encoder: the step 2 pi / counts.
  spec = {};
  spec.y.counts_per_rev = 4096;
  const Readings e = read(spec, 500);
  const double step = 2.0 * std::numbers::pi / 4096;
  for (long k = 0; k < 500; ++k) {
    const double n = e.y[static_cast<std::size_t>(k)] / step;
    EXPECT_NEAR(n, std::round(n), 1e-9);
    EXPECT_LE(std::abs(e.y[static_cast<std::size_t>(k)] - true_y(k)), 0.5 * step * (1 + 1e-12));
  }
}

// The quantiser is written inline (libm's round is a call): it must be std::round's
// step * round(v / step), half away from zero, for every double, halves and huge ones too.
TEST(Sensor, QuantisationIsStdRoundForEveryKindOfValue) {
  std::vector<double> values{0.0,
                             -0.0,
                             0.125,
                             -0.125,
                             0.375,
                             -0.375,
                             0.4999999999999999,
                             -0.4999999999999999,
                             0.5000000000000001,
                             1e15 + 0.5,
                             -(1e15 + 0.5),
                             0x1p52 + 1,
                             -0x1p52 - 3,
                             1e300,
                             -1e300,
                             5e-324,
                             0.25 * 3};
  std::mt19937_64 g(3);
  for (int i = 0; i < 20000; ++i) {
    double v;
    std::uint64_t bits = g();
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
    values.push_back(std::ldexp(static_cast<double>(g() >> 11), -50) - 4096.0);
  }
  for (const double step : {0.25, 1e-3, 2.0 * std::numbers::pi / 4096}) {
    InstrumentsSpec spec;
    spec.y.quantization = step;
    Instruments io(spec, 1, kT, 1);
    for (const double v : values) {
      ChannelSample cs;
      cs.x1 = v;
      io.measure(0, 0.0, cs);
      ASSERT_TRUE(same_bits(cs.y, step * std::round(v / step))) << v << " step " << step;
    }
  }
}

TEST(Sensor, ADelayIsAnExactShiftThatHoldsTheFirstReading) {
  InstrumentsSpec spec;
  spec.y.delay = 7;
  spec.y_dot.delay = 3;
  const Readings r = read(spec, 100);
  for (long k = 0; k < 100; ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_EQ(r.y[i], true_y(std::max(0L, k - 7))) << k;
    EXPECT_EQ(r.y_dot[i], true_rate(std::max(0L, k - 3))) << k;
  }
}

TEST(Sensor, TheDifferenceRateAndItsFilterFollowTheirFormulas) {
  InstrumentsSpec spec;
  spec.y.counts_per_rev = 2048;
  spec.y.delay = 2;
  spec.y_dot.source = RateSource::kDifference;
  const Readings raw = read(spec, 300);
  spec.y_dot.filter_time_constant = 4e-3;
  const Readings filtered = read(spec, 300);
  const double a = 1.0 - std::exp(-kT / 4e-3);
  double f = 0.0;
  for (std::size_t k = 0; k < 300; ++k) {
    const double v = k == 0 ? 0.0 : (raw.y[k] - raw.y[k - 1]) / kT;
    EXPECT_EQ(raw.y_dot[k], v) << k;
    f = k == 0 ? v : f + a * (v - f);
    EXPECT_NEAR(filtered.y_dot[k], f, 1e-12 * (1 + std::abs(f))) << k;
  }
  // The filter's DC gain is 1: a ramp's difference is its slope, and so is the filter's
  // output once its transient of exp(-t / tau) has gone.
  InstrumentsSpec ramp;
  ramp.y_dot.source = RateSource::kDifference;
  ramp.y_dot.filter_time_constant = 4e-3;
  Instruments io(ramp, 1, kT, 1);
  ChannelSample cs;
  for (int k = 0; k < 200; ++k) {
    cs.x1 = 2.5 * kT * k;
    io.measure(0, kT * k, cs);
  }
  EXPECT_NEAR(cs.y_dot, 2.5, 2.5 * std::exp(-199.0 * kT / 4e-3) + 1e-9);
}

TEST(Sensor, NoiseHasItsStandardDeviationZeroMeanAndNoCorrelation) {
  InstrumentsSpec spec;
  spec.y.noise = 1e-3;
  spec.y_dot.noise = 0.02;
  constexpr long kN = 40000;
  for (int c = 0; c < 2; ++c) {
    const Readings r = read(spec, kN, 12345, c);
    double sy = 0, syy = 0, sv = 0, svv = 0, syv = 0;
    for (long k = 0; k < kN; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const double ny = (r.y[i] - true_y(k)) / 1e-3, nv = (r.y_dot[i] - true_rate(k)) / 0.02;
      sy += ny, syy += ny * ny, sv += nv, svv += nv * nv, syv += ny * nv;
    }
    const double n = kN, my = sy / n, mv = sv / n;
    const double vy = (syy - n * my * my) / (n - 1), vv = (svv - n * mv * mv) / (n - 1);
    // 99.9 % bounds (3.29 sd): the mean's sd is 1 / sqrt(n); the variance's sqrt(2 / n).
    const double mean_bound = 3.29 / std::sqrt(n), var_bound = 3.29 * std::sqrt(2.0 / n);
    EXPECT_LT(std::abs(my), mean_bound) << c;
    EXPECT_LT(std::abs(mv), mean_bound) << c;
    EXPECT_LT(std::abs(vy - 1.0), var_bound) << c;
    EXPECT_LT(std::abs(vv - 1.0), var_bound) << c;
    EXPECT_LT(std::abs(syv / n - my * mv), mean_bound) << c;  // y and y' noise independent
  }
}

TEST(Sensor, NoiseRepeatsForASeedAndDiffersForAnotherOrAnotherChannel) {
  InstrumentsSpec spec;
  spec.y.noise = 1e-3;
  const Readings a = read(spec, 500, 7), b = read(spec, 500, 7), other = read(spec, 500, 8),
                 joint5 = read(spec, 500, 7, 1);
  EXPECT_EQ(a.y, b.y);
  int equal_seed = 0, equal_channel = 0;
  for (std::size_t k = 0; k < 500; ++k) {
    equal_seed += a.y[k] == other.y[k];
    equal_channel += a.y[k] == joint5.y[k];
  }
  EXPECT_EQ(equal_seed, 0);
  EXPECT_EQ(equal_channel, 0);
  // reset() starts the stream again.
  Instruments io(spec, 1, kT, 7);
  for (int pass = 0; pass < 2; ++pass) {
    io.reset();
    for (std::size_t k = 0; k < 50; ++k) {
      ChannelSample cs;
      cs.x1 = true_y(static_cast<long>(k));
      io.measure(0, kT * static_cast<double>(k), cs);
      EXPECT_EQ(cs.y, a.y[k]) << "pass " << pass;
    }
  }
}

TEST(Sensor, TheOutputDisturbanceIsPartOfTheTrueOutput) {
  InstrumentsSpec spec;
  spec.disturbance.output = "A * sin(2 * pi * t)";
  spec.parameters = {{"A", 0.3}};
  const Readings r = read(spec, 400);
  for (long k = 0; k < 400; ++k) {
    const double t = kT * static_cast<double>(k), d = 0.3 * std::sin(2 * std::numbers::pi * t);
    const auto i = static_cast<std::size_t>(k);
    EXPECT_NEAR(r.x1[i], true_y(k) + d, 1e-15);
    EXPECT_EQ(r.y[i], r.x1[i]);  // no sensor parts: the reading is the output
    // The rate gets d' = 0.6 pi cos(2 pi t), by a central difference with h = 1e-4 s.
    EXPECT_NEAR(r.y_dot[i],
                true_rate(k) + 0.6 * std::numbers::pi * std::cos(2 * std::numbers::pi * t), 1e-6);
  }
}

// --- Actuator -------------------------------------------------------------------------------

// The actuator's outputs for the commands u.
std::vector<double> actuate(const ActuatorParams& a, const std::vector<double>& u) {
  InstrumentsSpec spec;
  spec.actuator = a;
  Instruments io(spec, 1, kT, 1);
  std::vector<double> out;
  for (const double v : u) out.push_back(io.actuate(0, v));
  return out;
}

std::vector<double> commands(int n) {
  std::vector<double> u;
  for (int k = 0; k < n; ++k) u.push_back(10.0 * std::sin(0.05 * k) + (k % 17 == 0 ? 40.0 : 0.0));
  return u;
}

TEST(Actuator, DelayRateLimitAndDeadZoneAreTheirDefinitions) {
  const std::vector<double> u = commands(400);
  ActuatorParams a;
  a.delay = 2;
  std::vector<double> out = actuate(a, u);
  for (std::size_t k = 0; k < u.size(); ++k) EXPECT_EQ(out[k], k < 2 ? 0.0 : u[k - 2]) << k;

  a = {};
  a.rate_limit = 3000;  // 3 a sample
  out = actuate(a, u);
  double r = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    r += std::max(-3.0, std::min(3.0, u[k] - r));
    EXPECT_NEAR(out[k], r, 1e-12) << k;
    EXPECT_LE(std::abs(out[k] - (k ? out[k - 1] : 0.0)), 3.0 * (1 + 1e-12)) << k;
  }

  a = {};
  a.dead_zone = 2.5;
  out = actuate(a, u);
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double expected = std::abs(u[k]) <= 2.5 ? 0.0 : u[k] - (u[k] > 0 ? 2.5 : -2.5);
    EXPECT_EQ(out[k], expected) << k;
  }
  // Odd symmetry of the whole chain.
  a.rate_limit = 1000;
  a.delay = 1;
  std::vector<double> minus = u;
  for (double& v : minus) v = -v;
  const std::vector<double> plus_out = actuate(a, u), minus_out = actuate(a, minus);
  for (std::size_t k = 0; k < u.size(); ++k) EXPECT_EQ(minus_out[k], -plus_out[k]) << k;
}

// x1' = x2, x2' = b u: with the lag tau v' = u - v from v(0) = 0 and u = 1 held, the plant
// input is v(t) = 1 - exp(-t / tau).
TEST(Actuator, TheLagFollowsItsAnalyticStepResponse) {
  ExpressionPlantConfig config;
  config.h = "0";
  InstrumentsSpec spec;
  spec.actuator.time_constant = 0.02;
  ActuatedPlant plant(std::make_unique<ExpressionPlant>(config, 2.0, std::array{0.0, 0.0}), spec);
  ASSERT_EQ(plant.state_size(), 3u);
  std::vector<double> x = plant.initial_state();
  const std::vector<double> u{1.0};
  const double h = 1e-3;
  for (int k = 1; k <= 200; ++k) {
    plant.step(h * (k - 1), h, x, u);
    const double t = h * k, v = 1.0 - std::exp(-t / 0.02);
    // RK4 multiplies the lag's distance to 1 by R(z) = 1 - z + z^2/2 - z^3/6 + z^4/24 a step,
    // z = h / tau, where the exact factor is exp(-z): |R - exp(-z)| <= z^5 / 120, so after k
    // steps |R^k - exp(-k z)| <= k z^5 / 120 (both factors below 1).
    const double z = h / 0.02, bound = k * std::pow(z, 5) / 120.0;
    EXPECT_NEAR(plant.input_at(0, t, x, u), v, bound + 1e-15) << t;
    EXPECT_EQ(plant.input_at(0, t, x, u), x[2]);  // the plant's input is the lag's state
  }
  EXPECT_DOUBLE_EQ(plant.max_stable_step(), 2.5 * 0.02);
}

TEST(Actuator, TheInputDisturbanceIsAddedAtEveryStage) {
  // x2' = -x2 + b (u + d(t)) with d = D t against the same plant written with b D t in h.
  ExpressionPlantConfig bare, with_d;
  bare.h = "-x2";
  with_d.h = "-x2 + 3 * D * t";
  with_d.parameters = {{"D", 0.7}};
  InstrumentsSpec spec;
  spec.disturbance.input = "D * t";
  spec.parameters = {{"D", 0.7}};
  ActuatedPlant wrapped(std::make_unique<ExpressionPlant>(bare, 3.0, std::array{0.1, 0.0}), spec);
  ExpressionPlant reference(with_d, 3.0, {0.1, 0.0});
  std::vector<double> x = wrapped.initial_state(), y = reference.initial_state();
  const std::vector<double> u{0.4};
  for (int k = 0; k < 1000; ++k) {
    wrapped.step(1e-3 * k, 1e-3, x, u);
    reference.step(1e-3 * k, 1e-3, y, u);
  }
  EXPECT_NEAR(x[0], y[0], 1e-12);
  EXPECT_NEAR(x[1], y[1], 1e-12);
  EXPECT_NEAR(wrapped.input_at(0, 1.0, x, u), 0.4 + 0.7, 1e-15);
}

// --- The layer off is the bare plant ------------------------------------------------------

// Every part off but the layer forced into the loop gives the bare loop's bits: each part
// at zero is the identity (the filter's f + 1 (v - f) is not, and is skipped).
TEST(Instruments, EveryPartOffIsTheBareLoopBitForBit) {
  const InstrumentsSpec off;
  ASSERT_FALSE(off.samples_anything());
  ASSERT_FALSE(off.wraps_plant());
  auto run = [](Instruments* io) {
    PaperPlant plant(PaperPlantKind::kUnmatched, 1.0, {0.1, 0.0});
    const SineReference ref(1.0, 1.0, 0.0, 0.0);
    auto ctl = make_controller({.c1 = 10.0, .b0 = 1.0}, BrlParams<double>{.epsilon = 30.0},
                               ResoParams<double>{.omega0 = 10.0});
    std::vector<TraceRow> rows;
    SimConfig config{.duration = 2.0};
    const SimStatus st = simulate(
        plant, ref, {ctl.get()}, config, [&](int, const TraceRow& r) { rows.push_back(r); }, {},
        io);
    EXPECT_TRUE(st.ok());
    return rows;
  };
  Instruments io(off, 1, 1e-3, 1);
  const std::vector<TraceRow> bare = run(nullptr), layered = run(&io);
  ASSERT_EQ(bare.size(), layered.size());
  for (std::size_t k = 0; k < bare.size(); ++k)
    for (const auto& c : kTraceColumns)
      ASSERT_TRUE(same_bits(bare[k].*(c.member), layered[k].*(c.member)))
          << c.name << " at sample " << k;
  // And the bare loop is the core controller in a loop written here.
  PaperPlant plant(PaperPlantKind::kUnmatched, 1.0, {0.1, 0.0});
  SlidingModeController ctl({.c1 = 10.0, .b0 = 1.0}, Brl<double>({.epsilon = 30.0}),
                            Reso<double>({.omega0 = 10.0}));
  std::vector<double> x = plant.initial_state(), u{0.0};
  for (std::size_t k = 0; k < bare.size(); ++k) {
    const double t = 1e-3 * static_cast<double>(k);
    const ChannelSample cs = plant.sample(0, t, x, u);
    u[0] = ctl.update({std::sin(t), std::cos(t), -std::sin(t)}, {cs.y, cs.y_dot}, 1e-3);
    ASSERT_TRUE(same_bits(u[0], bare[k].u)) << k;
    ASSERT_TRUE(same_bits(cs.x1, bare[k].x1)) << k;
    ASSERT_EQ(bare[k].y_meas, bare[k].x1);
    ASSERT_EQ(bare[k].u_applied, bare[k].u);
    plant.step(t, 1e-3, x, u);
  }
}

}  // namespace
}  // namespace adrcsm::sim
