// The --grid and --vary parsers and the run count of src/sweep/spec.hpp, called directly.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "sweep/spec.hpp"
#include "sweep/sweep.hpp"

namespace {

using adrcsm::sweep::Axis;
using adrcsm::sweep::BadSpec;
using adrcsm::sweep::parse_grid;

// The message of the BadSpec that f throws, "" when it throws none.
template <class F>
std::string bad_spec(F&& f) {
  try {
    f();
  } catch (const BadSpec& e) {
    return e.what();
  }
  return "";
}

// Ends of opposite signs near the largest double: STOP - START overflows, and the values
// were inf and nan; a large span over many values: (STOP - START) i overflowed. Each value is
// checked against the same linspace in long double (x87: 15 exponent bits, so the difference does
// not overflow there), rounded once.
TEST(SweepSpec, GridBetweenHugeEndsOfOppositeSignsIsFiniteAndMonotone) {
  static_assert(std::numeric_limits<long double>::max_exponent > 1024);
  for (const std::string spec :
       {"k=-1e308:1e308:3", "k=-1.7976931348623157e308:1.7976931348623157e308:7",
        "k=1.5e308:-1.2e308:10", "k=-1e308:1e308:1000",
        // (STOP - START) i overflowed: -inf from the third value on (fuzz_sweep_spec).
        "k=0e308:-1.7976931348623157e308:1000", "k=0:1e308:3", "k=-1e308:-1e-300:100000"}) {
    const Axis axis = parse_grid(spec);
    const auto eq = spec.find('='), c1 = spec.find(':'), c2 = spec.rfind(':');
    const long double start = std::stold(spec.substr(eq + 1, c1 - eq - 1));
    const long double stop = std::stold(spec.substr(c1 + 1, c2 - c1 - 1));
    const long n = std::stol(spec.substr(c2 + 1));
    ASSERT_EQ(static_cast<long>(axis.values.size()), n) << spec;
    EXPECT_EQ(axis.values.front(), static_cast<double>(start)) << spec;
    EXPECT_EQ(axis.values.back(), static_cast<double>(stop)) << spec;
    for (long i = 0; i < n; ++i) {
      const double v = axis.values[i];
      ASSERT_TRUE(std::isfinite(v)) << spec << " value " << i;
      const double exact = static_cast<double>(
          start + (stop - start) * static_cast<long double>(i) / static_cast<long double>(n - 1));
      // Within a few units of the largest magnitude's last place (the sum of two rounded
      // terms near 1e308 is not exact near 0).
      EXPECT_NEAR(v, exact, 4 * std::ldexp(1.0, 1023 - 52)) << spec << " value " << i;
      if (i > 0) {
        if (start <= stop)
          EXPECT_LE(axis.values[i - 1], v) << spec << " value " << i;
        else
          EXPECT_GE(axis.values[i - 1], v) << spec << " value " << i;
      }
    }
  }
}

// An ordinary grid keeps its linspace values: START + (STOP - START) i / (COUNT - 1).
TEST(SweepSpec, OrdinaryGridIsTheLinspace) {
  const Axis axis = parse_grid("controller.BRL.law.epsilon=0.1:0.7:7");
  EXPECT_EQ(axis.key, "controller.BRL.law.epsilon");
  ASSERT_EQ(axis.values.size(), 7u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(axis.values[i], 0.1 + (0.7 - 0.1) * i / 6.0) << i;
  EXPECT_EQ(axis.values[6], 0.7);
}

// A number that no normal double holds is out of range, not "not a finite number"; the
// grid and vary parsers refuse subnormals as well.
TEST(SweepSpec, NumbersOutOfTheRangeOfDoublesAreOutOfRange) {
  const std::string range =
      "is out of range; allowed: 0 or a number of magnitude from 2.2250738585072014e-308 to "
      "1.7976931348623157e+308 (subnormals are rejected)";
  EXPECT_EQ(bad_spec([] { parse_grid("k=1e-400:1:3"); }),
            "--grid k=1e-400:1:3: START \"1e-400\" " + range);
  EXPECT_EQ(bad_spec([] { parse_grid("k=0:1e400:3"); }),
            "--grid k=0:1e400:3: STOP \"1e400\" " + range);
  EXPECT_EQ(bad_spec([] { parse_grid("k=0:1e-310:3"); }),
            "--grid k=0:1e-310:3: STOP \"1e-310\" " + range);
  EXPECT_EQ(bad_spec([] { adrcsm::sweep::parse_vary("k=normal(1,-5e-324)"); }),
            "--vary k=normal(1,-5e-324): second argument \"-5e-324\" " + range);
  EXPECT_EQ(bad_spec([] { adrcsm::sweep::parse_vary("k=uniform(1e-400x,1)"); }),
            "--vary k=uniform(1e-400x,1): first argument \"1e-400x\" is not a finite number");
  // The smallest normal and 0 are fine.
  EXPECT_EQ(bad_spec([] { parse_grid("k=0:2.2250738585072014e-308:2"); }), "");
}

TEST(SweepSpec, RunCountIsTheProductUpToTheLimit) {
  using adrcsm::sweep::count_runs;
  using adrcsm::sweep::kMaxSweepRuns;
  EXPECT_EQ(count_runs({}, 0), 1);
  EXPECT_EQ(count_runs({3, 4}, 0), 12);
  EXPECT_EQ(count_runs({3, 4}, 5), 60);
  EXPECT_EQ(count_runs({1000, 1000, 10}, 0), kMaxSweepRuns);
  EXPECT_EQ(bad_spec([] {
              count_runs({1000, 1000, 10}, 2);
            }),
            "more than 10000000 runs (1000 x 1000 x 10 x 2: the --grid COUNTs and --samples), the "
            "limit of one sweep");
}

}  // namespace
