// adrcsm tune's argument parsers (src/tune/spec.hpp): the box and its scales, the
// statistic of an evaluation's draws against its definition, and the formulas in the metric
// names, with the exact error each bad one gets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tune/problem.hpp"
#include "tune/spec.hpp"

namespace {

using namespace adrcsm::tune;
using namespace adrcsm::sweep;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const BadSpec& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FreeKey, EndsAreExactAndTheMiddleIsTheScalesMean) {
  const FreeKey lin = parse_free("controller.BRL.c1=0.1:0.7");
  EXPECT_FALSE(lin.log);
  EXPECT_EQ(lin.value_at(0.0), 0.1);
  EXPECT_EQ(lin.value_at(1.0), 0.7);
  EXPECT_DOUBLE_EQ(lin.value_at(0.5), 0.4);
  const FreeKey log = parse_free("controller.BRL.law.epsilon=10:1000");
  EXPECT_TRUE(log.log);
  EXPECT_EQ(log.value_at(0.0), 10.0);
  EXPECT_EQ(log.value_at(1.0), 1000.0);
  EXPECT_DOUBLE_EQ(log.value_at(0.5), 100.0);  // the geometric mean
  for (const FreeKey& k : {lin, log})
    for (double u = 0; u <= 1; u += 0.125) EXPECT_NEAR(k.unit_of(k.value_at(u)), u, 1e-14);
  // Outside [0, 1] and outside the box: clamped.
  EXPECT_EQ(log.value_at(-0.5), 10.0);
  EXPECT_EQ(log.value_at(2.0), 1000.0);
  EXPECT_EQ(log.unit_of(1e6), 1.0);
  EXPECT_EQ(lin.unit_of(-5), 0.0);
}

TEST(FreeKey, TheLogScaleIsTheDefaultFromTwoDecadesOnAndCanBeChosen) {
  EXPECT_TRUE(parse_free("k=3:300").log);
  EXPECT_FALSE(parse_free("k=3:299").log);
  EXPECT_FALSE(parse_free("k=0:1000").log);
  EXPECT_FALSE(parse_free("k=3:300:linear").log);
  EXPECT_TRUE(parse_free("k=1:2:log").log);
  EXPECT_EQ(error_of([] { parse_free("k=0:2:log"); }),
            "--free k=0:2:log: a log scale needs LO > 0");
  EXPECT_EQ(error_of([] { parse_free("k=2:2"); }), "--free k=2:2: needs LO < HI");
  EXPECT_EQ(error_of([] { parse_free("k=1:2:cubic"); }),
            "--free k=1:2:cubic: expected KEY=LO:HI, KEY=LO:HI:log or KEY=LO:HI:linear, e.g. "
            "controller.BRL.c1=3:300");
  EXPECT_EQ(error_of([] { parse_free("k=1:nan"); }),
            "--free k=1:nan: HI \"nan\" is not a finite number");
  EXPECT_EQ(error_of([] { parse_free("k=-1e308:1e308"); }),
            "--free k=-1e308:1e308: HI - LO overflows; give a narrower box");
}

// HI / LO overflows here (1e600): the scale is computed in logarithms, so the values between
// stay between (they were all HI).
TEST(FreeKey, ALogBoxWhoseRatioOverflowsStillSpansIt) {
  const FreeKey k = parse_free("k=1e-300:1e300");
  ASSERT_TRUE(k.log);
  EXPECT_EQ(k.value_at(0.0), 1e-300);
  EXPECT_EQ(k.value_at(1.0), 1e300);
  EXPECT_NEAR(std::log10(k.value_at(0.5)), 0.0, 1e-12);
  EXPECT_NEAR(std::log10(k.value_at(0.75)), 150.0, 1e-10);
  EXPECT_NEAR(k.unit_of(1.0), 0.5, 1e-15);
}

// numpy's default percentile, Hyndman and Fan's type 7, in their own terms: with m = 1 - p,
// j = floor(n p + m) and g = n p + m - j, Q(p) = (1 - g) x_(j) + g x_(j+1), x_(k) the k-th
// smallest (1-based; x_(n+1) read as x_(n)).
double type7(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size()), np_m = n * p + (1 - p);
  const auto j = static_cast<std::size_t>(std::floor(np_m));
  const double g = np_m - static_cast<double>(j);
  const double xj = v[j - 1], xj1 = j < v.size() ? v[j] : v[j - 1];
  return (1 - g) * xj + g * xj1;
}

TEST(Reduce, FiniteDrawsGiveTheirMeanP95AndMax) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> d(0.0, 1.0);
  for (const std::size_t n : {1u, 2u, 7u, 20u, 101u}) {
    std::vector<double> v(n);
    for (double& x : v) x = d(rng);
    double sum = 0;
    for (double x : v) sum += x;
    EXPECT_NEAR(reduce(v, Statistic::kMean), sum / static_cast<double>(n), 1e-14 * sum) << n;
    EXPECT_NEAR(reduce(v, Statistic::kP95), type7(v, 0.95), 1e-13 * type7(v, 0.95)) << n;
    EXPECT_EQ(reduce(v, Statistic::kMax), *std::max_element(v.begin(), v.end())) << n;
  }
  EXPECT_TRUE(std::isnan(reduce({}, Statistic::kMean)));
}

TEST(Reduce, AFailedDrawIsWorstAndP95ToleratesUnderFivePercent) {
  std::vector<double> v(100);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(i);
  v[3] = kNaN;  // one failure in 100: p95 interpolates x[94] and x[95], both finite
  EXPECT_EQ(reduce(v, Statistic::kMean), kInf);
  EXPECT_EQ(reduce(v, Statistic::kMax), kInf);
  std::vector<double> finite = v;
  finite[3] = kInf;
  std::sort(finite.begin(), finite.end());
  EXPECT_DOUBLE_EQ(reduce(v, Statistic::kP95), finite[94] + 0.05 * (finite[95] - finite[94]));
  for (std::size_t i = 0; i < 5; ++i) v[10 + i] = kInf;  // six failures: x[95] is one
  EXPECT_EQ(reduce(v, Statistic::kP95), kInf);
}

TEST(Formula, EvaluatesInTheMetricNamesAndSaysWhichItUses) {
  const auto names = formula_names({""});
  ASSERT_EQ(names.front(), "steady_error");
  const Formula f = parse_objective("itae + 1e-4*tv_u", names);
  std::vector<double> values(names.size(), 0.0);
  const auto at = [&](const char* n) {
    return std::find(names.begin(), names.end(), n) - names.begin();
  };
  values[at("itae")] = 2.5;
  values[at("tv_u")] = 3e4;
  EXPECT_DOUBLE_EQ(f(values), 2.5 + 3.0);
  EXPECT_EQ(f.used(), (std::vector<std::string>{"tv_u", "itae"}));
  // Channels of a plant with more than one: NAME_CHANNEL.
  const auto two = formula_names({"joint4", "joint5"});
  EXPECT_EQ(two.size(), 2 * names.size());
  EXPECT_EQ(two[0], "steady_error_joint4");
  EXPECT_EQ(two[1], "steady_error_joint5");
  EXPECT_EQ(error_of([&] { parse_objective("itae", two); }).substr(0, 115),
            "--objective \"itae\": unknown name \"itae\" (a plant of several channels has one per "
            "channel: itae_joint4, itae_joint5)");
}

TEST(Formula, ConstraintsAreGAtMostZeroEitherWay) {
  const auto names = formula_names({""});
  std::vector<double> values(names.size(), 0.0);
  const auto u = std::find(names.begin(), names.end(), "u_max_abs") - names.begin();
  values[u] = 42;
  const Constraint at_most = parse_constraint("u_max_abs <= 50", names);
  EXPECT_EQ(at_most.g(values), 42.0 - 50.0);
  const Constraint at_least = parse_constraint("2*u_max_abs >= 100", names);
  EXPECT_EQ(at_least.g(values), 100.0 - 84.0);
  EXPECT_EQ(parse_constraint("u_max_abs < 50", names).g(values), -8.0);
  EXPECT_EQ(error_of([&] { parse_constraint("u_max_abs == 50", names); }),
            "--constraint \"u_max_abs == 50\": has ==: expected LHS <= RHS or LHS >= RHS, e.g. "
            "\"u_max_abs <= 50\"");
  EXPECT_EQ(error_of([&] { parse_constraint("1 <= u_max_abs <= 50", names); }),
            "--constraint \"1 <= u_max_abs <= 50\": has more than one comparison: expected LHS <= "
            "RHS or LHS >= RHS, e.g. \"u_max_abs <= 50\"");
  EXPECT_EQ(error_of([&] { parse_constraint("u_max_abs <= ", names); }).substr(0, 45),
            "--constraint \"u_max_abs <= \": the right side ");
}

TEST(Formula, OneValueOfAtLeastOneMetric) {
  const auto names = formula_names({""});
  EXPECT_EQ(error_of([&] { parse_objective("itae,tv_u", names); }),
            "--objective \"itae,tv_u\": has 2 comma-separated results; a formula is one value");
  EXPECT_EQ(error_of([&] { parse_objective("itae=1", names); }),
            "--objective \"itae=1\": has =, which muParser reads as an assignment; a formula is "
            "one value");
  EXPECT_EQ(error_of([&] { parse_objective("2*3", names); }).substr(0, 78),
            "--objective \"2*3\": uses no metric, so every point is as good as any; the names");
  EXPECT_EQ(error_of([&] { parse_constraint("3 <= 2", names); }).substr(0, 72),
            "--constraint \"3 <= 2\": uses no metric, so it holds everywhere or nowhere");
  EXPECT_EQ(error_of([&] { parse_constraint("u_max_abs <= 200, 1e9", names); }),
            "--constraint \"u_max_abs <= 200, 1e9\": the right side \" 200, 1e9\": has 2 "
            "comma-separated results; a formula is one value");
  // Comparisons inside a side are the constraint's own error, not an assignment.
  EXPECT_EQ(parse_constraint("u_max_abs>=1", names).g(std::vector<double>(names.size(), 3.0)),
            -2.0);
}

TEST(StagePlan, SplitsTheBudgetAfterTheScenarioAndNeverStarvesDirect) {
  // 64 evaluations, 2 keys: 1 + 38 global + 25 local.
  EXPECT_EQ(stage_plan(64, 2).global, 38);
  EXPECT_EQ(stage_plan(64, 2).local, 25);
  for (long budget = 4; budget < 300; ++budget)
    for (std::size_t n = 1; n < 6; ++n) {
      if (budget < static_cast<long>(2 * n + 2)) continue;
      const StagePlan p = stage_plan(budget, n);
      EXPECT_EQ(1 + p.global + p.local, budget);
      EXPECT_GE(p.global, static_cast<long>(2 * n + 1));
      EXPECT_TRUE(p.local == 0 || p.local >= static_cast<long>(2 * n + 3));
    }
}

}  // namespace
