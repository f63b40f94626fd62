// MetricsAccumulator against series whose metrics are known in closed form, and its
// suffix-maximum convergence time against a brute-force computation.
#include "sim/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <random>
#include <vector>

namespace adrcsm::sim {
namespace {

// Feeds N samples t_k = k T of e1(t), s(t), u(t) and returns the metrics.
Metrics run(const MetricsConfig& c, double T, long n, const std::function<double(double)>& e1,
            const std::function<double(double)>& s, const std::function<double(double)>& u) {
  MetricsAccumulator acc(c, T, static_cast<double>(n - 1) * T);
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
  const Metrics m = run(
      c, T, n, [](double t) { return std::exp(-t); }, [](double t) { return 5.0 * std::exp(-t); },
      [](double) { return -3.0; });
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
  EXPECT_NEAR(m.convergence_time, static_cast<double>(k0) * T, 1e-12);
  // 5 exp(-t) <= 1e-2 from t = ln(500) on: the first sample at or after it.
  EXPECT_NEAR(m.reaching_time, std::ceil(std::log(500.0) / T) * T, 1e-12);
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
  // Never above the steady error: converged from the first sample.
  EXPECT_EQ(m.convergence_time, 0.0);
  EXPECT_NEAR(m.iau, 2.0 * N * T, 1e-12);
}

TEST(Metrics, AlternatingCommandHasTotalVariationTwoPerStep) {
  const double T = 1e-3;
  const long n = 501;
  MetricsAccumulator acc({}, T, static_cast<double>(n - 1) * T);
  for (long k = 0; k < n; ++k) acc.add(static_cast<double>(k) * T, 0.0, 0.0, k % 2 ? -1.0 : 1.0);
  const Metrics m = acc.finish();
  EXPECT_DOUBLE_EQ(m.tv_u, 2.0 * static_cast<double>(n - 1));
  EXPECT_NEAR(m.iau, static_cast<double>(n) * T, 1e-13);
}

TEST(Metrics, ConvergenceTimeIsTheSampleAfterTheLastExceedance) {
  // |e1| stays at 0.1 over the steady window (last 1 s), exceeds it at t = 3.0 and
  // t = 5.5 (the last exceedance), and is below it elsewhere.
  const double T = 0.5;
  const std::vector<double> e1{2.0, 1.0,  0.05, 0.02, 0.01, 0.0, -0.3, 0.05,
                               0.0, 0.01, 0.02, -0.2, 0.03, 0.1, -0.1, 0.05};
  const double end = static_cast<double>(e1.size() - 1) * T;  // 7.5
  MetricsConfig c;
  c.steady_window = 1.0;  // samples at 6.5, 7.0, 7.5
  MetricsAccumulator acc(c, T, end);
  for (std::size_t k = 0; k < e1.size(); ++k) acc.add(static_cast<double>(k) * T, e1[k], 1.0, 0.0);
  const Metrics m = acc.finish();
  EXPECT_DOUBLE_EQ(m.steady_error, 0.1);
  EXPECT_DOUBLE_EQ(m.convergence_time, 6.0);  // the -0.2 at t = 5.5 is the last exceedance
  EXPECT_DOUBLE_EQ(m.e_max, 2.0);
}

TEST(Metrics, ReachingTimeIsTheFirstSampleWithinTheTolerance) {
  const double T = 0.1;
  const std::vector<double> s{5.0, -3.0, 1.0, 0.02, -0.01, 0.5, 0.001};
  MetricsConfig c;
  c.reaching_tolerance = 0.01;
  MetricsAccumulator acc(c, T, static_cast<double>(s.size() - 1) * T);
  for (std::size_t k = 0; k < s.size(); ++k) acc.add(static_cast<double>(k) * T, 0.0, s[k], 0.0);
  EXPECT_DOUBLE_EQ(acc.finish().reaching_time, 4.0 * T);  // |-0.01| <= 0.01

  MetricsAccumulator never(c, T, 1.0);
  for (int k = 0; k <= 10; ++k) never.add(k * T, 0.0, 0.5 + k, 0.0);
  EXPECT_TRUE(std::isnan(never.finish().reaching_time));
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
      [](double t) { return t * t; });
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
  // The steady window ends at window_end: max over [4.5, 5] is 5; e1 < 5 before t = 5, so
  // it converged at the first sample of the window.
  EXPECT_NEAR(m.steady_error, 5.0, 1e-12);
  EXPECT_NEAR(m.convergence_time, 2.0, 1e-12);
  // s = t never reaches 1e-3 inside the window (it does at t = 0, outside it).
  EXPECT_TRUE(std::isnan(m.reaching_time));
}

TEST(Metrics, EmptyWindowGivesNoSamples) {
  MetricsConfig c;
  c.window_start = 20.0;
  c.window_end = 30.0;
  const Metrics m = run(
      c, 0.1, 50, [](double) { return 1.0; }, zero, [](double) { return 1.0; });
  EXPECT_EQ(m.samples, 0);
  // Nothing is defined over no samples: every metric is NaN (null in metrics.json).
  for (double v : {m.steady_error, m.convergence_time, m.iau, m.tv_u, m.e_ave, m.e_max, m.ise,
                   m.itae, m.reaching_time})
    EXPECT_TRUE(std::isnan(v));
}

// Brute force: the steady error as the max over the last `window` samples, and the first
// sample time from which every later |e1| is within it.
struct Brute {
  double steady_error, convergence_time;
};
Brute brute_force(const std::vector<double>& e1, double T, std::size_t window_samples) {
  const std::size_t n = e1.size();
  double steady = 0.0;
  for (std::size_t k = n - window_samples; k < n; ++k) steady = std::max(steady, std::abs(e1[k]));
  for (std::size_t k = 0; k < n; ++k) {
    bool within = true;
    for (std::size_t j = k; j < n && within; ++j) within = std::abs(e1[j]) <= steady;
    if (within) return {steady, static_cast<double>(k) * T};
  }
  return {steady, NAN};
}

TEST(Metrics, ConvergenceTimeAgreesWithBruteForceOnRandomSeries) {
  std::mt19937 rng(20220731);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  std::uniform_real_distribution<double> rate(0.2, 3.0);
  const double T = 0.01;
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 200 + static_cast<std::size_t>(trial) * 3;
    const double lambda = rate(rng);
    const double floor = 0.01 * (1.0 + noise(rng));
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
    MetricsAccumulator acc(c, T, static_cast<double>(n - 1) * T);
    for (std::size_t k = 0; k < n; ++k) acc.add(static_cast<double>(k) * T, e1[k], 0.0, 0.0);
    const Metrics m = acc.finish();
    const Brute b = brute_force(e1, T, window_samples);
    ASSERT_EQ(m.steady_error, b.steady_error) << "trial " << trial;
    ASSERT_NEAR(m.convergence_time, b.convergence_time, 1e-9) << "trial " << trial;
    double e_max = 0.0;
    for (const double v : e1) e_max = std::max(e_max, std::abs(v));
    ASSERT_EQ(m.e_max, e_max) << "trial " << trial;
  }
}

}  // namespace
}  // namespace adrcsm::sim
