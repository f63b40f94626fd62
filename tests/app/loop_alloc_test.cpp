// The simulation loop allocates nothing per sample: the heap allocations of a run do not
// grow with its length. And a run's effort approaches the analytic minimum for exact
// tracking when the law does not chatter.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "sim/any_controller.hpp"
#include "sim/paper_plants.hpp"
#include "sim/reference.hpp"
#include "sim/simulate.hpp"
#include "support/alloc_counter.hpp"

using adrcsm_test::g_allocations;

namespace adrcsm::sim {
namespace {

// Allocations of one run of `samples` samples of the unmatched plant, BRL + the observer.
long allocations_of_run(long samples, const ObserverConfig& observer, Mode mode) {
  PaperPlant plant(PaperPlantKind::kUnmatched, 1.0, {0.0, 0.0});
  SineReference reference(1.0, 1.0, 0.0, 0.0);
  auto ctl = make_controller({.c1 = 10.0}, BrlParams<double>{.epsilon = 30.0, .a = 0.5}, observer);
  std::vector<AnyController*> controllers{ctl.get()};
  SimConfig config;
  config.sample_time = 1e-3;
  config.duration = static_cast<double>(samples) * config.sample_time;
  config.mode = mode;
  double sum = 0.0;
  const long before = g_allocations.load();
  const SimStatus status = simulate(plant, reference, controllers, config,
                                    [&](int, const TraceRow& row) { sum += std::abs(row.e1); });
  const long count = g_allocations.load() - before;
  EXPECT_TRUE(status.ok()) << status.message;
  EXPECT_EQ(status.samples, samples);
  EXPECT_TRUE(std::isfinite(sum));
  return count;
}

TEST(Loop, AllocatesNothingPerSample) {
  const ObserverConfig observers[] = {
      NoObserverParams{}, ModelObserverParams{}, ResoParams<double>{.omega0 = 10.0},
      UsdeParams<double>{.k = 0.1}, LesoParams<double>{.omega0 = 50.0}};
  for (const auto& obs : observers) {
    for (Mode mode : {Mode::kSampled, Mode::kContinuous}) {
      const long short_run = allocations_of_run(1000, obs, mode);
      const long long_run = allocations_of_run(20000, obs, mode);
      EXPECT_EQ(long_run, short_run)
          << config_key(obs) << (mode == Mode::kSampled ? " sampled" : " continuous");
    }
  }
}

TEST(Loop, SmoothLawEffortApproachesTheExactTrackingMinimum) {
  // Exact tracking of xd = sin(t) on the nominal plant (x2' = sin(x1) + x2 + u) needs
  // u = -sin(t) - sin(sin(t)) - cos(t); its integral of |u| over [0, 10] is the least
  // effort any tracking controller can spend there once on the reference.
  double minimum = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double t = (k + 0.5) * 10.0 / n;
    minimum += std::abs(-std::sin(t) - std::sin(std::sin(t)) - std::cos(t)) * 10.0 / n;
  }
  PaperPlant plant(PaperPlantKind::kNominal, 1.0, {0.0, 0.0});
  SineReference reference(1.0, 1.0, 0.0, 0.0);
  auto ctl = make_controller({.c1 = 30.0},
                             SprlParams<double>{.epsilon = 100.0, .alpha = 0.5, .delta = 0.5},
                             ModelObserverParams{});
  std::vector<AnyController*> controllers{ctl.get()};
  SimConfig config;
  config.duration = 10.0;
  config.sample_time = 1e-4;
  double iau = 0.0, iau_after_transient = 0.0;
  simulate(plant, reference, controllers, config, [&](int, const TraceRow& row) {
    iau += std::abs(row.u) * config.sample_time;
    if (row.t >= 0.5) iau_after_transient += std::abs(row.u) * config.sample_time;
  });
  // Once on the reference the effort is the minimum's share of [0.5, 10] to 1 %.
  double tail_minimum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = (k + 0.5) * 10.0 / n;
    if (t >= 0.5)
      tail_minimum += std::abs(-std::sin(t) - std::sin(std::sin(t)) - std::cos(t)) * 10.0 / n;
  }
  EXPECT_NEAR(iau_after_transient, tail_minimum, 0.01 * tail_minimum);
  EXPECT_GT(iau, minimum);
}

}  // namespace
}  // namespace adrcsm::sim
