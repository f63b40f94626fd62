// run::numeric_reaching_time (src/run/runner.cpp, Boost.Odeint) against each law's closed
// form (sim::reaching_time, include/adrcsm/reaching_time.hpp), two independent
// computations, and run::reaching_row, which reports both.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "run/run.hpp"
#include "sim/any_controller.hpp"
#include "support/type_lists.hpp"

namespace {

using adrcsm::ReachKind;
using adrcsm::sim::LawConfig;

// The row of `law` from s0: a finite-time law reaches 0 at its closed-form time (to `rel`),
// an asymptotic one is not reached.
void expect_row_agrees(const LawConfig& law, double s0, double rel = 1e-9) {
  const auto row = adrcsm::run::reaching_row("law", law, s0, 100.0);
  if (row.kind == ReachKind::kFinite) {
    ASSERT_TRUE(row.numeric.has_value())
        << adrcsm::sim::config_key(law) << " s0 = " << s0 << ", closed form " << row.analytic;
    EXPECT_NEAR(*row.numeric, row.analytic, rel * row.analytic)
        << adrcsm::sim::config_key(law) << " s0 = " << s0;
  } else if (row.kind == ReachKind::kAsymptotic) {
    EXPECT_FALSE(row.numeric.has_value())
        << adrcsm::sim::config_key(law) << " s0 = " << s0 << ": " << *row.numeric;
  }
}

template <class Law>
class EveryLawNumeric : public ::testing::Test {};
using Laws = adrcsm_test::TypesOf<adrcsm::AllLaws<double>>;
TYPED_TEST_SUITE(EveryLawNumeric, Laws);

// At the gains the Params default to, from s0 = 6 down to near DBL_MIN. On the way s passes
// through the subnormals: BRL from 1e-300 stalled there and was "not reached"; SPRL and
// DHRL (linear near 0) were "reached" at 7.75 s and 9.98 s as s rounded to 0.
TYPED_TEST(EveryLawNumeric, AgreesWithTheClosedFormFromSixDownToNearDblMin) {
  const LawConfig law = typename TypeParam::Params{};
  const double dbl_min = std::numeric_limits<double>::min();
  for (const double s0 : {6.0, -6.0, 1e-5, 1e-100, 1e-300, -1e-300, 4 * dbl_min}) {
    // From s0 near DBL_MIN the subnormal tail, where s has few digits, is a good part of
    // the time (PRL: sqrt(s) / eps ~ 1e-154 s from DBL_MIN on): 1e-6 there.
    expect_row_agrees(law, s0, std::abs(s0) < 1e-250 ? 1e-6 : 1e-9);
  }
}

// Gains at the edges of their domains: finite-time laws whose rate itself runs into the
// subnormals (eps |s|^alpha with a tiny eps), and asymptotic laws so steep near 0 that the
// integration's time-left test or its rounding says "reached".
TEST(ReachingRow, AgreesWithTheClosedFormAtExtremeGains) {
  expect_row_agrees(adrcsm::PrlParams<double>{.epsilon = 1e-155, .alpha = 0.5}, 1e-300, 1e-6);
  expect_row_agrees(adrcsm::BrlParams<double>{.epsilon = 1e-150, .a = 0.5}, 1e-300, 1e-6);
  expect_row_agrees(adrcsm::CrlParams<double>{.epsilon = 1e-300}, 1e-290, 1e-9);
  expect_row_agrees(adrcsm::DhrlParams<double>{.a = 1e17}, 1e-300);
  expect_row_agrees(adrcsm::DhrlParams<double>{.a = 1e12}, 6.0);
  expect_row_agrees(adrcsm::SprlParams<double>{.epsilon = 5, .alpha = 0.1, .delta = 1e-15}, 6.0);
  // The rounded crossing is kept, not lost: SPRL from 1e-300.
  const auto sprl = adrcsm::run::reaching_row("SPRL", adrcsm::SprlParams<double>{}, 1e-300, 100.0);
  ASSERT_TRUE(sprl.rounded_to_zero.has_value());
  EXPECT_GT(*sprl.rounded_to_zero, 0.0);
  EXPECT_EQ(adrcsm::run::numeric_text(sprl).rfind("not reached (s rounded to 0 at ", 0), 0u)
      << adrcsm::run::numeric_text(sprl);
}

}  // namespace
