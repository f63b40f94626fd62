// MetricsAccumulator against series whose metrics are known in closed form, its settling
// and first-entry times against a brute-force computation, and its memory: O(1).
#include "sim/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include "support/alloc_counter.hpp"

namespace adrcsm::sim {
namespace {

constexpr double kNoBand = 1e300;  // no |e1| is outside it

// Feeds N samples t_k = k T of e1(t), s(t), u(t) and returns the metrics.
Metrics run(const MetricsConfig& c, double T, long n, const std::function<double(double)>& e1,
            const std::function<double(double)>& s, const std::function<double(double)>& u,
            double band = kNoBand) {
  MetricsAccumulator acc(c, T, static_cast<double>(n - 1) * T, band);
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * T;
    acc.add(t, e1(t), s(t), u(t));
  }
  return acc.finish();
}

double zero(double) { return 0.0; }
TEST(Metrics, DecayingExponentialHasClosedFormSums) {
  const double T = 1e-2;
  const long n = 1000;  // t in [0, 9.99]
  MetricsConfig c;
  c.steady_window = 2.0;
  const double band = 0.05;
  const Metrics m = run(
      c, T, n, [](double t) { return std::exp(-t); }, [](double t) { return 5.0 * std::exp(-t); },
      [](double) { return -3.0; }, band);
  const double q = std::exp(-T), N = static_cast<double>(n);
  EXPECT_EQ(m.samples, n);
  EXPECT_DOUBLE_EQ(m.e_max, 1.0);
  EXPECT_NEAR(m.e_ave, (1.0 - std::pow(q, N)) / (1.0 - q) / N, 1e-14);
  EXPECT_NEAR(m.ise, T * (1.0 - std::pow(q, 2 * N)) / (1.0 - q * q), 1e-13);
  // sum_{k<N} k q^k = q (1 - N q^(N-1) + (N-1) q^N) / (1 - q)^2
  const double sum_kq =
      q * (1.0 - N * std::pow(q, N - 1.0) + (N - 1.0) * std::pow(q, N)) / ((1.0 - q) * (1.0 - q));
  EXPECT_NEAR(m.itae, T * T * sum_kq, 1e-12);
  EXPECT_NEAR(m.iau, 3.0 * N * T, 1e-12);
  EXPECT_EQ(m.tv_u, 0.0);
  // The steady window is the last 2 s: samples k = 799 .. 999; |e1| decreases, so its
  // maximum is at its first sample and the error exceeds it at every sample before.
  const long k0 = n - 1 - 200;
  EXPECT_DOUBLE_EQ(m.steady_error, std::exp(-static_cast<double>(k0) * T));
  // exp(-t) enters the band once, at t = ln(1 / band), and stays: both times are that
  // crossing. Interpolating exp linearly between samples misplaces it by at most about
  // T^2 / 8 (the chord's distance over the slope), far less than one sample.
  EXPECT_NEAR(m.settling_time, std::log(1.0 / band), T * T);
  EXPECT_NEAR(m.first_entry_time, std::log(1.0 / band), T * T);
  EXPECT_EQ(m.u_max_abs, 3.0);
  // |s| = 5 exp(-t) is 5 exp(-7.99) < 1e-2 / 2 over the steady window, so the level is the
  // tolerance 1e-2, which s crosses once, at t = ln(500) (interpolated as above).
  EXPECT_EQ(m.reaching_level, 1e-2);
  EXPECT_NEAR(m.reaching_time, std::log(500.0), T * T);
}

TEST(Metrics, ConstantErrorClosedForms) {
  const double T = 0.05, e = -0.25;
  const long n = 200;
  const Metrics m = run(
      {}, T, n, [&](double) { return e; }, [](double) { return 1.0; }, [](double) { return 2.0; });
  const double N = static_cast<double>(n);
  EXPECT_DOUBLE_EQ(m.e_ave, e);  // signed
  EXPECT_DOUBLE_EQ(m.e_max, 0.25);
  EXPECT_NEAR(m.ise, e * e * N * T, 1e-13);
  EXPECT_NEAR(m.itae, 0.25 * T * T * N * (N - 1.0) / 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.steady_error, 0.25);
  // No band was given (kNoBand): never outside it, settled and inside from the first sample.
  EXPECT_EQ(m.settling_time, 0.0);
  EXPECT_EQ(m.first_entry_time, 0.0);
  EXPECT_NEAR(m.iau, 2.0 * N * T, 1e-12);
}

TEST(Metrics, AlternatingCommandHasTotalVariationTwoPerStep) {
  const double T = 1e-3;
  const long n = 501;
  MetricsAccumulator acc({}, T, static_cast<double>(n - 1) * T, kNoBand);
  for (long k = 0; k < n; ++k) acc.add(static_cast<double>(k) * T, 0.0, 0.0, k % 2 ? -1.0 : 1.0);
  const Metrics m = acc.finish();
  EXPECT_DOUBLE_EQ(m.tv_u, 2.0 * static_cast<double>(n - 1));
  EXPECT_NEAR(m.iau, static_cast<double>(n) * T, 1e-13);
  // A jump of 2 every sample is 2 / T per second, whatever the run's length.
  EXPECT_NEAR(m.chattering_index, 2.0 / T, 1e-9);
  EXPECT_EQ(m.u_max_abs, 1.0);
}

TEST(Metrics, SettlingAndFirstEntryOfAnUndershootDifferInClosedForm) {
  // e1 = 2 exp(-2t) - exp(-t) = 2x^2 - x with x = exp(-t): from 1 it falls through the band
  // +-B, crosses 0 at t = ln 2, undershoots to -1/8 at t = ln 4 (outside the band) and
  // comes back to 0 from below. It first enters the band where 2x^2 - x = B, and is last
  // outside it where 2x^2 - x = -B on the way back (the smaller root x).
  const double T = 1e-3, B = 0.05;
  const Metrics m = run(
      {}, T, 10000, [](double t) { return 2.0 * std::exp(-2.0 * t) - std::exp(-t); }, zero, zero,
      B);
  const double entry = -std::log((1.0 + std::sqrt(1.0 + 8.0 * B)) / 4.0);
  const double settle = -std::log((1.0 - std::sqrt(1.0 - 8.0 * B)) / 4.0);
  EXPECT_NEAR(m.first_entry_time, entry, T * T);
  EXPECT_NEAR(m.settling_time, settle, T * T);
  EXPECT_GT(m.settling_time - m.first_entry_time, 2.0);  // the undershoot lies between
}

TEST(Metrics, AnErrorOutsideTheBandAtTheEndHasNotSettled) {
  // e1 = t - 1 over [0, 3]: inside |e1| <= 0.5 on [0.5, 1.5] only. Linear, so the
  // interpolated entry is exact.
  const double T = 0.01;
  const Metrics m = run(
      {}, T, 301, [](double t) { return t - 1.0; }, zero, zero, 0.5);
  EXPECT_NEAR(m.first_entry_time, 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(m.settling_time));

  // Never inside: neither time is defined.
  const Metrics never = run(
      {}, T, 100, [](double) { return 1.0; }, zero, zero, 0.5);
  EXPECT_TRUE(std::isnan(never.first_entry_time));
  EXPECT_TRUE(std::isnan(never.settling_time));

  // |e1| equal to the band is inside it.
  const Metrics edge = run(
      {}, T, 100, [](double) { return -0.5; }, zero, zero, 0.5);
  EXPECT_EQ(edge.first_entry_time, 0.0);
  EXPECT_EQ(edge.settling_time, 0.0);
}

TEST(Metrics, AccumulatorHoldsNoMemoryThatGrowsWithTheRun) {
  // Trivially copyable: it owns no heap memory at all (a std::vector member would not be).
  static_assert(std::is_trivially_copyable_v<MetricsAccumulator>);
  // An error that decreases strictly for a million samples, the case the old
  // convergence_time stored one entry per sample for, allocates nothing.
  const double T = 1e-3;
  const long n = 1000000;
  MetricsAccumulator acc({}, T, static_cast<double>(n - 1) * T, 5e-4);
  const long before = adrcsm_test::g_allocations.load();
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * T;
    acc.add(t, 1.0 / (1.0 + t), 0.0, 0.0);
  }
  const Metrics m = acc.finish();
  EXPECT_EQ(adrcsm_test::g_allocations.load(), before);
  EXPECT_TRUE(std::isnan(m.settling_time));  // 1 / (1 + t) > 5e-4 until t = 1999
  EXPECT_TRUE(std::isnan(m.first_entry_time));
}

TEST(Metrics, BandIsAbsoluteOrRelativeToTheReferencesPeakToPeak) {
  const long n = 10000;
  const double T = 1e-3;
  // A step's height, from the 0 before it, whether it steps at 0 or later.
  const StepParams step{.value = -3.0, .time = 0.0};
  EXPECT_EQ(reference_peak_to_peak(step, StepReference(step), n, T), 3.0);
  const StepParams late{.value = 2.0, .time = 4.0};
  EXPECT_EQ(reference_peak_to_peak(late, StepReference(late), n, T), 2.0);
  // 2 sin(t) + 5 over 10 s: 4, up to the samples' distance from the peaks (2 (1 - cos(T/2))).
  const SineParams sine{.amplitude = 2.0, .omega = 1.0, .phase = 0.0, .offset = 5.0};
  EXPECT_NEAR(reference_peak_to_peak(sine, SineReference(sine), n, T), 4.0, 1e-6);
  // Over 0.5 s, sin(t) rises from 0 to sin(0.499) at the last sample.
  const SineParams unit{};
  EXPECT_NEAR(reference_peak_to_peak(unit, SineReference(unit), 500, T), std::sin(0.499), 1e-15);

  MetricsConfig c;
  EXPECT_DOUBLE_EQ(metrics_band(c, 4.0), 0.08);  // default: 2 %
  c.band_relative = 0.1;
  EXPECT_DOUBLE_EQ(metrics_band(c, 4.0), 0.4);
  c.band = 1e-5;  // absolute: the reference does not matter
  EXPECT_EQ(metrics_band(c, 4.0), 1e-5);
}

TEST(Metrics, SettlingTimeIsTheCrossingAfterTheLastExceedance) {
  // The band is 0.1: |e1| exceeds it at t = 3.0 and t = 5.5 (the last exceedance, by 0.2
  // - 0.1 of the way down to 0.03 at t = 6.0) and is within it elsewhere after t = 0.5.
  const double T = 0.5;
  const std::vector<double> e1{2.0, 1.0,  0.05, 0.02, 0.01, 0.0, -0.3, 0.05,
                               0.0, 0.01, 0.02, -0.2, 0.03, 0.1, -0.1, 0.05};
  const double end = static_cast<double>(e1.size() - 1) * T;  // 7.5
  MetricsConfig c;
  c.steady_window = 1.0;  // samples at 6.5, 7.0, 7.5
  MetricsAccumulator acc(c, T, end, 0.1);
  for (std::size_t k = 0; k < e1.size(); ++k) acc.add(static_cast<double>(k) * T, e1[k], 1.0, 0.0);
  const Metrics m = acc.finish();
  EXPECT_DOUBLE_EQ(m.steady_error, 0.1);
  EXPECT_NEAR(m.settling_time, 5.5 + 0.5 * (0.2 - 0.1) / (0.2 - 0.03), 1e-12);
  // First inside between t = 0.5 (|e1| = 1) and t = 1.0 (0.05).
  EXPECT_NEAR(m.first_entry_time, 0.5 + 0.5 * (1.0 - 0.1) / (1.0 - 0.05), 1e-12);
  EXPECT_DOUBLE_EQ(m.e_max, 2.0);
}

// Feeds s_k at t_k = k T (e1 = u = 0) over a run ending at end_time.
Metrics reaching(const MetricsConfig& c, double T, const std::vector<double>& s, double end_time) {
  MetricsAccumulator acc(c, T, end_time, kNoBand);
  for (std::size_t k = 0; k < s.size(); ++k) acc.add(static_cast<double>(k) * T, 0.0, s[k], 0.0);
  return acc.finish();
}

TEST(Metrics, ReachingTimeIsTheFirstTimeTheJoinedSamplesAreWithinTheLevel) {
  const double T = 0.1;
  MetricsConfig c;
  c.reaching_tolerance = 0.01;
  c.steady_window = 0.25;  // samples 6 to 9 (half a sample of slack)
  auto end = [&](const std::vector<double>& s) { return static_cast<double>(s.size() - 1) * T; };
  // s changes sign between 0.3 (0.03) and 0.4 (-0.02): the line between them is within the
  // tolerance from 0.3 + T (0.03 - 0.01) / 0.05 on, though the first sample within it is at
  // 0.6. The steady band 0.002 is less than half the tolerance: the level is the tolerance.
  const std::vector<double> tol{5.0, 3.0, 1.0, 0.03, -0.02, 0.5, 0.001, 0.002, -0.001, 0.001};
  const Metrics a = reaching(c, T, tol, end(tol));
  EXPECT_EQ(a.reaching_level, 0.01);
  EXPECT_NEAR(a.reaching_time, 0.3 + T * (0.03 - 0.01) / 0.05, 1e-15);
  // Halving from 4, then chattering at +-0.1: the level is twice the band, 0.2, reached
  // between 0.4 (0.25) and 0.5 (0.125).
  const std::vector<double> band{4.0, 2.0, 1.0, 0.5, 0.25, 0.125, 0.1, -0.1, 0.1, -0.1};
  const Metrics b = reaching(c, T, band, end(band));
  EXPECT_EQ(b.reaching_level, 0.2);
  EXPECT_NEAR(b.reaching_time, 0.4 + T * (0.25 - 0.2) / (0.25 - 0.125), 1e-15);
  // A band offset from 0 (a constant disturbance's): never within the tolerance, within
  // twice its band 0.5 from between 0.1 (1.5) and 0.2 (0.8) on.
  const std::vector<double> offset{3.0, 1.5, 0.8, 0.5, 0.45, 0.5, 0.45, 0.5, 0.45, 0.5};
  const Metrics o = reaching(c, T, offset, end(offset));
  EXPECT_EQ(o.reaching_level, 1.0);
  EXPECT_NEAR(o.reaching_time, 0.1 + T * (1.5 - 1.0) / (1.5 - 0.8), 1e-15);
  // |s| at the level is within it: the first sample.
  const std::vector<double> inside{0.2, -0.1, 0.1, -0.1, 0.1, -0.1, 0.1, -0.1, 0.1, -0.1};
  EXPECT_EQ(reaching(c, T, inside, end(inside)).reaching_time, 0.0);
  // A run stopped before its steady window (it was to end at 10 s): the level is the
  // tolerance, and the last sample is above it, so it has not reached.
  const Metrics stopped = reaching(c, T, band, 10.0);
  EXPECT_EQ(stopped.reaching_level, 0.01);
  EXPECT_TRUE(std::isnan(stopped.reaching_time));
  // A non-finite last s is above every level.
  std::vector<double> blown = band;
  blown.back() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(reaching(c, T, blown, end(blown)).reaching_time));
}

TEST(Metrics, WindowRestrictsTheSamples) {
  // e1 = t and u = t^2 on t_k = k T over [0, 10); the window [2, 5] keeps t = 2 .. 5.
  const double T = 0.01;
  const long n = 1000;
  MetricsConfig c;
  c.window_start = 2.0;
  c.window_end = 5.0;
  c.steady_window = 0.5;
  c.reaching_tolerance = 1e-3;
  const Metrics m = run(
      c, T, n, [](double t) { return t; }, [](double t) { return t; },
      [](double t) { return t * t; }, 6.0);
  EXPECT_EQ(m.samples, 301);
  EXPECT_NEAR(m.e_max, 5.0, 1e-12);
  EXPECT_NEAR(m.e_ave, 3.5, 1e-12);
  // u is increasing inside the window: its total variation is u(5) - u(2).
  EXPECT_NEAR(m.tv_u, 25.0 - 4.0, 1e-9);
  // iau = T sum t_k^2 for k = 200..500; ise the same for e1 = t.
  // Both are T sum t_k^2 over k = 200..500 = T^3 (S(500) - S(199)), S(n) = n(n+1)(2n+1)/6.
  auto squares = [](double k) { return k * (k + 1.0) * (2.0 * k + 1.0) / 6.0; };
  const double sum_t2 = T * T * (squares(500.0) - squares(199.0));
  EXPECT_NEAR(m.iau, T * sum_t2, 1e-9);
  EXPECT_NEAR(m.ise, T * sum_t2, 1e-9);
  // itae = T sum t_k |e1_k| = T sum t_k^2 as well, with absolute (not window) time.
  EXPECT_NEAR(m.itae, T * sum_t2, 1e-9);
  // The steady window ends at window_end: max over [4.5, 5] is 5.
  EXPECT_NEAR(m.steady_error, 5.0, 1e-12);
  // e1 <= 5 < 6 = the band inside the window (it is 9.99 at the run's end, outside it):
  // inside and settled from the window's first sample.
  EXPECT_NEAR(m.settling_time, 2.0, 1e-12);
  EXPECT_NEAR(m.first_entry_time, 2.0, 1e-12);
  EXPECT_NEAR(m.chattering_index, (25.0 - 4.0) / 3.0, 1e-9);
  // s = t grows: its steady band is 5 (the max over [4.5, 5]), the level 10, which s never
  // exceeds inside the window, so it is inside from the window's first sample; the level
  // says that it is no settled band.
  EXPECT_NEAR(m.reaching_level, 10.0, 1e-12);
  EXPECT_NEAR(m.reaching_time, 2.0, 1e-12);
}

TEST(Metrics, EmptyWindowGivesNoSamples) {
  MetricsConfig c;
  c.window_start = 20.0;
  c.window_end = 30.0;
  const Metrics m = run(
      c, 0.1, 50, [](double) { return 1.0; }, zero, [](double) { return 1.0; });
  EXPECT_EQ(m.samples, 0);
  // Nothing is defined over no samples: every metric is NaN (null in metrics.json).
  for (const auto& col : kMetricColumns) EXPECT_TRUE(std::isnan(m.*(col.member))) << col.name;
}

// Brute force: the steady error as the max over the last `window` samples; the settling
// time from the last sample outside the band, searched backwards; the first entry from the
// first sample inside it.
struct Brute {
  double steady_error, settling_time, first_entry_time;
};
Brute brute_force(const std::vector<double>& e1, double T, std::size_t window_samples,
                  double band) {
  const std::size_t n = e1.size();
  Brute b{0.0, NAN, NAN};
  for (std::size_t k = n - window_samples; k < n; ++k)
    b.steady_error = std::max(b.steady_error, std::abs(e1[k]));
  auto cross = [&](std::size_t k) {  // between samples k (outside) and k + 1 (inside)
    const double a0 = std::abs(e1[k]), a1 = std::abs(e1[k + 1]);
    return (static_cast<double>(k) + (a0 - band) / (a0 - a1)) * T;
  };
  for (std::size_t k = n; k-- > 0;) {
    if (std::abs(e1[k]) <= band) continue;
    if (k + 1 < n) b.settling_time = cross(k);
    break;
  }
  if (std::none_of(e1.begin(), e1.end(), [&](double v) { return std::abs(v) > band; }))
    b.settling_time = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (std::abs(e1[k]) > band) continue;
    b.first_entry_time = k == 0 ? 0.0 : cross(k - 1);
    break;
  }
  return b;
}

// Brute force for reaching_time: the level from the last `window` samples, then the first
// sample or segment on which the line s_k + tau (s_k+1 - s_k), tau in [0, 1], is within it,
// solved on the signed line.
struct BruteReaching {
  double level, time;
};
BruteReaching brute_reaching(const std::vector<double>& s, double T, std::size_t window,
                             double tol) {
  const std::size_t n = s.size();
  double band = 0.0;
  for (std::size_t k = n - window; k < n; ++k) band = std::max(band, std::abs(s[k]));
  const double level = std::max(tol, 2.0 * band);
  if (std::abs(s[n - 1]) > level) return {level, NAN};
  if (std::abs(s[0]) <= level) return {level, 0.0};
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double a = s[k], b = s[k + 1];
    if (!std::isfinite(a) || !std::isfinite(b)) {  // no line through a non-finite end
      if (std::abs(b) <= level) return {level, static_cast<double>(k + 1) * T};
      continue;
    }
    double tau = NAN;
    if (a > level && b <= level) tau = (a - level) / (a - b);     // down through +level
    if (a < -level && b >= -level) tau = (-level - a) / (b - a);  // up through -level
    if (!std::isnan(tau)) return {level, (static_cast<double>(k) + tau) * T};
  }
  return {level, NAN};
}

TEST(Metrics, ReachingTimeAgreesWithBruteForceOnRandomSeries) {
  // Decays at random rates to a floor of random chattering, sometimes below half the
  // tolerance (the level is the tolerance), sometimes above it (twice the band), with
  // bursts; a third of them change sign every sample from a random time on, a third settle
  // off 0; some lose samples (NaN: no line through them) before the last 40.
  std::mt19937 rng(20261220);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double T = 0.01, tol = 0.01;
  int at_tolerance = 0, at_band = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 100 + static_cast<std::size_t>(trial) * 3;
    const double rate = 1.0 + 2.0 * (1.0 + unit(rng)), floor = 0.01 * (1.0 + unit(rng));
    const double chatter_from = 1.0 + unit(rng), offset = 0.01 * (1.0 + unit(rng));
    std::vector<double> s(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) * T;
      s[k] = 3.0 * std::exp(-rate * t) * (1.0 + 0.3 * unit(rng)) + floor * unit(rng);
      if (unit(rng) > 0.97) s[k] *= 5.0;                                 // a burst
      if (trial % 3 == 1 && t > chatter_from && k % 2) s[k] = -s[k];     // a sign-changing cycle
      if (trial % 3 == 2) s[k] += offset;                                // a band off 0
      if (trial % 7 == 3 && unit(rng) > 0.95 && k + 40 < n) s[k] = NAN;  // a lost sample
    }
    MetricsConfig c;
    c.reaching_tolerance = tol;
    c.steady_window = 0.3;  // the last 31 samples (half a sample of slack)
    const Metrics m = reaching(c, T, s, static_cast<double>(n - 1) * T);
    const BruteReaching b = brute_reaching(s, T, 31, tol);
    ASSERT_EQ(m.reaching_level, b.level) << "trial " << trial;
    ASSERT_EQ(std::isnan(m.reaching_time), std::isnan(b.time)) << "trial " << trial;
    if (!std::isnan(b.time)) {
      ASSERT_NEAR(m.reaching_time, b.time, 1e-12) << "trial " << trial;
    }
    (b.level == tol ? at_tolerance : at_band)++;
  }
  EXPECT_GT(at_tolerance, 30);
  EXPECT_GT(at_band, 30);
}

TEST(Metrics, ReachingTimePastTheRecordsCapacityIsInterpolatedAcrossABlock) {
  // |s| = 10 exp(-t / 2) falls for 15 s, then chatters at +-0.05 (a sign change every
  // sample): the level is 0.1, reached at 2 ln(100) = 9.2 s, and the approach is a new
  // nearest sample 15000 times at T = 1 ms, before and after the crossing, so the record
  // holds blocks of 16 samples. The crossing inside a block is interpolated across its 16
  // ms: the exponential's chord misplaces it by about (16 ms)^2 / 16, far less than 0.1 ms.
  const double T = 1e-3;
  const long n = 20000;
  std::vector<double> s(static_cast<std::size_t>(n));
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * T;
    s[static_cast<std::size_t>(k)] = t < 15.0 ? 10.0 * std::exp(-t / 2.0) : (k % 2 ? 0.05 : -0.05);
  }
  MetricsConfig c;
  c.reaching_tolerance = 1e-6;
  const Metrics m = reaching(c, T, s, static_cast<double>(n - 1) * T);
  const BruteReaching b = brute_reaching(s, T, 2001, 1e-6);
  ASSERT_GT(15.0 / T, 8.0 * kMaxReachingRecords);
  EXPECT_EQ(m.reaching_level, b.level);
  EXPECT_EQ(b.level, 0.1);
  EXPECT_NEAR(b.time, 2.0 * std::log(100.0), T * T);
  EXPECT_NEAR(m.reaching_time, b.time, 1e-4);
  // The crossing at the start of the approach stays exact: the level 9 (a tolerance that
  // high) is crossed on the first segment, which a block keeps in full.
  c.reaching_tolerance = 9.9;
  const Metrics early = reaching(c, T, s, static_cast<double>(n - 1) * T);
  EXPECT_NEAR(early.reaching_time, brute_reaching(s, T, 2001, 9.9).time, 1e-12);
}

TEST(Metrics, ReachingTimeIsNotMeasuredWhereTheSteadyWindowIsTheWholeWindow) {
  // The steady window from the first sample on: twice its band holds every sample, so a
  // level above the tolerance measures nothing; at the tolerance it still does.
  const double T = 0.1;
  const std::vector<double> band{4.0, 2.0, 1.0, 0.5, 0.25, 0.125, 0.1, -0.1, 0.1, -0.1};
  MetricsConfig c;
  c.reaching_tolerance = 0.01;
  c.steady_window = 2.0;  // longer than the run
  const Metrics m = reaching(c, T, band, 0.9);
  EXPECT_EQ(m.reaching_level, 8.0);
  EXPECT_TRUE(std::isnan(m.reaching_time));
  c.reaching_tolerance = 10.0;
  EXPECT_EQ(reaching(c, T, band, 0.9).reaching_time, 0.0);
}

TEST(Metrics, SettlingAndFirstEntryAgreeWithBruteForceOnRandomSeries) {
  std::mt19937 rng(20220731);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  std::uniform_real_distribution<double> rate(0.2, 3.0);
  const double T = 0.01;
  int settled = 0, unsettled = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 200 + static_cast<std::size_t>(trial) * 3;
    const double lambda = rate(rng);
    const double floor = 0.01 * (1.0 + noise(rng));
    const double band = 0.015 * (1.0 + noise(rng));
    std::vector<double> e1(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) * T;
      // A decaying error on a chattering floor, with occasional bursts.
      e1[k] = std::exp(-lambda * t) * noise(rng) + floor * noise(rng);
      if (trial % 4 == 0 && noise(rng) > 0.98) e1[k] *= 20.0;
    }
    const std::size_t window_samples = 51;  // steady_window = 0.5 s: 51 samples
    MetricsConfig c;
    c.steady_window = 0.5;
    MetricsAccumulator acc(c, T, static_cast<double>(n - 1) * T, band);
    for (std::size_t k = 0; k < n; ++k) acc.add(static_cast<double>(k) * T, e1[k], 0.0, 0.0);
    const Metrics m = acc.finish();
    const Brute b = brute_force(e1, T, window_samples, band);
    ASSERT_EQ(m.steady_error, b.steady_error) << "trial " << trial;
    ASSERT_EQ(std::isnan(m.settling_time), std::isnan(b.settling_time)) << "trial " << trial;
    if (std::isnan(b.settling_time)) {
      ++unsettled;
    } else {
      ++settled;
      ASSERT_NEAR(m.settling_time, b.settling_time, 1e-9) << "trial " << trial;
    }
    ASSERT_EQ(std::isnan(m.first_entry_time), std::isnan(b.first_entry_time)) << "trial " << trial;
    if (!std::isnan(b.first_entry_time)) {
      ASSERT_NEAR(m.first_entry_time, b.first_entry_time, 1e-9) << "trial " << trial;
    }
    double e_max = 0.0;
    for (const double v : e1) e_max = std::max(e_max, std::abs(v));
    ASSERT_EQ(m.e_max, e_max) << "trial " << trial;
  }
  // Both outcomes occur, so both branches were compared.
  EXPECT_GT(settled, 10);
  EXPECT_GT(unsettled, 10);
}

}  // namespace
}  // namespace adrcsm::sim
