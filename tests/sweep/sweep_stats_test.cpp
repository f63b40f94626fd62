// The sweep's statistics against values computed by hand from their definitions, the
// --metric list and its error text, the metrics' units, and tic labels that never repeat.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "report/figures.hpp"
#include "sweep/stats.hpp"

namespace adrcsm::sweep {
namespace {

// Type 7 by hand: x = 1, 2, 3, 4 (n = 4): h = 3 q; p5: h = 0.15, 1 + 0.15 = 1.15; p50: h = 1.5,
// 2.5; p95: h = 2.85, 3 + 0.85 = 3.85. Order of the input does not matter.
TEST(SampleStats, QuantilesInterpolateBetweenOrderStatistics) {
  std::vector<double> v = {4, 1, 3, 2};
  const SampleStats s = sample_stats(v);
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.p5, 1.15);
  EXPECT_DOUBLE_EQ(s.p50, 2.5);
  EXPECT_DOUBLE_EQ(s.p95, 3.85);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  // Sample variance: ((1.5^2 + 0.5^2) * 2) / 3 = 5 / 3.
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(5.0 / 3.0));
}

// The textbook sample 2, 4, 4, 4, 5, 5, 7, 9: mean 5, squares summing to 32, so sd =
// sqrt(32 / 7); the median is the mean of the 4th and 5th values, (4 + 5) / 2.
TEST(SampleStats, MeanAndSampleStandardDeviationOfAKnownSample) {
  std::vector<double> v = {9, 4, 5, 4, 2, 7, 4, 5};
  const SampleStats s = sample_stats(v);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(32.0 / 7.0));
  EXPECT_DOUBLE_EQ(s.p50, 4.5);
}

// 0, 1, ..., 100: the q-quantile of type 7 is exactly 100 q.
TEST(SampleStats, QuantilesOfAnEvenlySpacedSampleAreItsPercentages) {
  std::vector<double> v;
  for (int i = 100; i >= 0; --i) v.push_back(i);
  const SampleStats s = sample_stats(v);
  EXPECT_DOUBLE_EQ(s.p5, 5.0);
  EXPECT_DOUBLE_EQ(s.p50, 50.0);
  EXPECT_DOUBLE_EQ(s.p95, 95.0);
}

TEST(SampleStats, OneValueHasNoStandardDeviationAndNoneHasNothing) {
  std::vector<double> one = {3.5};
  const SampleStats s = sample_stats(one);
  EXPECT_EQ(s.n, 1);
  EXPECT_TRUE(std::isnan(s.sd));
  EXPECT_DOUBLE_EQ(s.p5, 3.5);
  EXPECT_DOUBLE_EQ(s.p95, 3.5);
  std::vector<double> none;
  const SampleStats e = sample_stats(none);
  EXPECT_EQ(e.n, 0);
  EXPECT_TRUE(std::isnan(e.mean));
  EXPECT_TRUE(std::isnan(e.p50));
}

// Runs that stop early add to the counts but not to the values; a completed run's null
// metric is counted as undefined.
TEST(PointStats, CountsRunsByReasonAndKeepsOnlyCompletedDefinedValues) {
  PointStats p(1, {"steady_error", "reaching_time"}, 3);
  sim::SimStatus done, stopped;
  stopped.reason = sim::StopReason::kStateBound;
  sim::Metrics a, b, c;
  a.steady_error = 1.0, a.reaching_time = 0.5;
  b.steady_error = 3.0;  // reaching_time NaN: never reached
  c.steady_error = 100.0, c.reaching_time = 0.1;
  p.add(0, done, a);
  p.add(0, done, b);
  p.add(0, stopped, c);
  p.finish();
  EXPECT_EQ(p.counts(0).runs, 3);
  EXPECT_EQ(p.counts(0).not_completed(), 1);
  EXPECT_EQ(p.counts(0).reasons[static_cast<int>(sim::StopReason::kStateBound)], 1);
  EXPECT_EQ(p.stats(0, 0).stats.n, 2);
  EXPECT_DOUBLE_EQ(p.stats(0, 0).stats.mean, 2.0);
  EXPECT_DOUBLE_EQ(p.stats(0, 0).stats.max, 3.0);
  EXPECT_EQ(p.stats(0, 1).stats.n, 1);
  EXPECT_EQ(p.stats(0, 1).undefined, 1);
  p.clear();
  EXPECT_EQ(p.counts(0).runs, 0);
  EXPECT_EQ(p.stats(0, 1).undefined, 0);
}

TEST(SweepMetrics, ListsRepeatsAllAndDefaults) {
  using V = std::vector<std::string>;
  EXPECT_EQ(sweep_metrics({}), (V{"steady_error", "settling_time", "chattering_index"}));
  // Given in any order and several times: once each, in the order of metrics.json.
  EXPECT_EQ(sweep_metrics({"tv_u,iau", "iau"}), (V{"iau", "tv_u"}));
  EXPECT_EQ(sweep_metrics({"all"}).size(), std::size(sim::kMetricColumns));
}

TEST(SweepMetrics, AnUnknownMetricNamesTheAllowedOnes) {
  try {
    sweep_metrics({"iau,steady_eror"});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "--metric steady_eror: unknown metric; the metrics are steady_error, settling_time, "
              "first_entry_time, iau, tv_u, chattering_index, u_max_abs, e_ave, e_max, ise, itae, "
              "reaching_time, reaching_level, or all");
  }
  EXPECT_THROW(sweep_metrics({""}), std::invalid_argument);
}

TEST(MetricUnit, FromThePlotWords) {
  scenario::PlotSpec plot{.output_unit = "rad", .input_unit = "N m", .time_unit = "s"};
  EXPECT_EQ(metric_unit("steady_error", plot), "rad");
  EXPECT_EQ(metric_unit("settling_time", plot), "s");
  EXPECT_EQ(metric_unit("iau", plot), "N m s");
  EXPECT_EQ(metric_unit("chattering_index", plot), "N m / s");
  EXPECT_EQ(metric_unit("ise", plot), "rad^2 s");
  EXPECT_EQ(metric_unit("itae", plot), "rad s^2");
  EXPECT_EQ(metric_unit("ise", scenario::PlotSpec{}), "(output units)^2 s");
  // Every metric has one.
  for (const auto& m : sweep_metrics({"all"})) EXPECT_FALSE(metric_unit(m, plot).empty()) << m;
}

// The labels gnuplot writes at the tics linear_axis sets, with its format: every range
// (the 1-D figure of steady errors around 6e-5 repeated "0.00006") gives distinct labels.
TEST(LinearAxis, TicLabelsNeverRepeat) {
  const std::pair<double, double> ranges[] = {
      {5.5e-5, 6.1e-5}, {0.00060, 0.00061}, {0, 0.0025}, {10, 100},   {-3, 3},
      {1e6, 1.2e6},     {123.4, 123.4},     {0, 0},      {1e-9, 3e-9}};
  for (const auto& [lo, hi] : ranges) {
    const auto settings = report::linear_axis("y", lo, hi);
    double step = 0, from = lo, to = hi;
    std::string format;
    for (const auto& s : settings) {
      std::sscanf(s.c_str(), "set ytics %lf", &step);
      if (s.starts_with("set format y '")) format = s.substr(14, s.size() - 15);
      if (s.starts_with("set yrange")) std::sscanf(s.c_str(), "set yrange [%lf:%lf]", &from, &to);
    }
    ASSERT_GT(step, 0.0) << lo << " " << hi;
    ASSERT_FALSE(format.empty()) << lo << " " << hi;
    std::set<std::string> labels;
    int tics = 0;
    for (double t = std::floor(from / step) * step; t <= to + step; t += step, ++tics) {
      char text[64];
      std::snprintf(text, sizeof text, format.c_str(), t);
      labels.insert(text);
    }
    EXPECT_EQ(static_cast<int>(labels.size()), tics) << lo << " " << hi << " " << format;
    EXPECT_GE(tics, 3) << lo << " " << hi;
    EXPECT_LE(tics, 9) << lo << " " << hi;
  }
}

TEST(LinearAxis, NoTicsForARangeNoStepCanCut) {
  // hi - lo overflows to inf: no step, and no conversion of a logarithm of 0 to int.
  for (const auto& s : report::linear_axis("y", -1e308, 1e308))
    EXPECT_FALSE(s.starts_with("set ytics")) << s;
  EXPECT_TRUE(report::linear_axis("y", NAN, 1.0).empty());
}

TEST(LogScale, OnlyForPositiveValuesSpanningMoreThanTwoDecades) {
  EXPECT_TRUE(report::use_log_scale(1e-5, 1e-2, false));
  EXPECT_FALSE(report::use_log_scale(1.0, 99.0, false));
  EXPECT_TRUE(report::use_log_scale(1.0, 99.0, true));
  EXPECT_FALSE(report::use_log_scale(0.0, 1e3, true));  // 0 has no logarithm
  EXPECT_FALSE(report::use_log_scale(-1.0, 1e3, false));
}

}  // namespace
}  // namespace adrcsm::sweep
