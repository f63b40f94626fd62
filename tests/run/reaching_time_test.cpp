// run::numeric_reaching_time (src/run/reaching.cpp, Boost.Odeint) against each law's closed
// form (sim::reaching_time, include/adrcsm/reaching_time.hpp), two independent
// computations, and run::reaching_row, which reports both.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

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
  // SPRL from 1e-300 is linear near 0: its last stretch, below 2^-1050, is read as such and
  // not reached (it was "reached" as s rounded to 0 in the subnormals).
  const auto sprl = adrcsm::run::reaching_row("SPRL", adrcsm::SprlParams<double>{}, 1e-300, 100.0);
  EXPECT_FALSE(sprl.rounded_to_zero.has_value());
  EXPECT_FALSE(sprl.numeric.has_value());
  EXPECT_EQ(adrcsm::run::numeric_text(sprl), "not reached within 100 s");
}

}  // namespace

namespace {

// A scan over gains and initial values, every case either agreeing with the closed form
// within kReachingAgreement (0.1 %) or refused or given up with its reason: none silently
// wrong, and none left disagreeing (such a case would be flagged in the row and its text).
//
// Grid: per gain g in {1e-300, 1e-200, 1e-100, 1e-10, 1, 1e10, 1e100, 1e200, 1e300} and
// s0 in {1e-300, 1e-150, 1e-5, 6, 1e5, 1e150, 1e300} (+ and - for 6), that is 9 x 8 = 72
// pairs, for CRL (epsilon = g), PRL (epsilon = g, alpha 0.5 and 0.99), ERL (epsilon = g),
// BRL (epsilon = g, a = 0.5) and SPRL (epsilon = g, asymptotic): 6 x 72 = 432 cases, of
// which those whose closed form itself underflows (2) are left out. On this grid 331 agree
// and 99 are refused or gave up (rates or time scales past the doubles' range).
TEST(ReachingRow, EveryCaseOfAGainAndS0ScanAgreesOrSaysWhyNot) {
  const std::vector<double> gains{1e-300, 1e-200, 1e-100, 1e-10, 1.0, 1e10, 1e100, 1e200, 1e300};
  const std::vector<double> s0s{1e-300, 1e-150, 1e-5, 6.0, -6.0, 1e5, 1e150, 1e300};
  int cases = 0, agreed = 0, said = 0, flagged = 0;
  for (const double g : gains) {
    const std::vector<LawConfig> laws{
        adrcsm::CrlParams<double>{.epsilon = g},
        adrcsm::PrlParams<double>{.epsilon = g, .alpha = 0.5},
        adrcsm::PrlParams<double>{.epsilon = g, .alpha = 0.99},
        adrcsm::ErlParams<double>{.epsilon = g, .alpha = 0.5, .beta = 2, .p = 1},
        adrcsm::BrlParams<double>{.epsilon = g, .a = 0.5},
        adrcsm::SprlParams<double>{.epsilon = g, .alpha = 0.5, .delta = 0.5}};
    for (const LawConfig& law : laws) {
      for (const double s0 : s0s) {
        const auto row = adrcsm::run::reaching_row("law", law, s0, 100.0);
        const std::string where = std::string(adrcsm::sim::config_key(law)) +
                                  " g = " + std::to_string(g) + " s0 = " + std::to_string(s0) +
                                  ": " + adrcsm::run::numeric_text(row);
        ++cases;
        if (!row.refused.empty() || row.gave_up_after) {
          EXPECT_FALSE(row.numeric.has_value()) << where;
          EXPECT_FALSE(row.refused.empty()) << where;  // the reason
          ++said;
          continue;
        }
        if (row.kind == ReachKind::kFinite && row.analytic < std::numeric_limits<double>::min()) {
          --cases;  // the closed form itself underflows: left out (see above)
          continue;
        }
        if (row.kind == ReachKind::kFinite) {
          const double t = row.analytic;
          if (row.numeric && std::abs(*row.numeric - t) <= 1e-3 * t) {
            EXPECT_FALSE(row.disagreement.has_value()) << where;
            ++agreed;
          } else {
            EXPECT_TRUE(row.disagreement.has_value()) << where;  // said, not silent
            EXPECT_NE(adrcsm::run::numeric_text(row).find("disagrees with the closed form by"),
                      std::string::npos)
                << where;
            ++flagged;
          }
        } else if (row.kind == ReachKind::kAsymptotic) {
          EXPECT_FALSE(row.numeric.has_value()) << where;
          ++agreed;
        }
      }
    }
  }
  EXPECT_EQ(flagged, 0);
  EXPECT_EQ(cases, 430);
  EXPECT_GE(agreed, 331);  // fewer would be a case lost to a refusal
  std::printf("%d cases: %d agree, %d refused or gave up, %d flagged as disagreeing\n", cases,
              agreed, said, flagged);
}

// PRL eps = 1000, alpha = 0.99 from s0 = 6 (closed form 0.1018 s) was "not reached within
// 2.02 s": the steps stalled at s = 1e-300, where the absolute tolerance let a step's stages
// cancel across 0. Now it agrees, the last 0.07 % of its time (below 2^-1050) by the law's
// power there.
TEST(ReachingRow, PrlNearlyLinearAgreesFromSix) {
  const auto row = adrcsm::run::reaching_row(
      "PRL", adrcsm::PrlParams<double>{.epsilon = 1000, .alpha = 0.99}, 6.0, 100.0);
  ASSERT_EQ(row.kind, ReachKind::kFinite);
  EXPECT_NEAR(row.analytic, std::pow(6.0, 0.01) / (1000 * 0.01), 1e-12);
  ASSERT_TRUE(row.numeric.has_value()) << adrcsm::run::numeric_text(row);
  EXPECT_NEAR(*row.numeric, row.analytic, 1e-9 * row.analytic);
  EXPECT_FALSE(row.disagreement.has_value());
}

// From s0 = 1e-300 the nearly linear PRL (eps = 1, alpha = 0.99) has a rate |s|^0.99 that is
// subnormal below |s| = DBL_MIN^(1/0.99) = 1.73e-311, and |s|^0.01 / 0.01 = 0.0781 s, 78 % of
// its time, is left there, where doubles cannot follow s (it gave 0.0429 s against the
// closed form's 0.1): refused with that share. PRL alpha = 0.5 spends 1e-8 of its time below
// 2^-1050 and agrees; SPRL, linear near 0, is not reached.
TEST(ReachingRow, TheTinyS0RegimeIsComputedOrRefusedWithItsShare) {
  using adrcsm::run::numeric_text;
  const auto near_linear = adrcsm::run::reaching_row(
      "PRL", adrcsm::PrlParams<double>{.epsilon = 1, .alpha = 0.99}, 1e-300, 100.0);
  EXPECT_FALSE(near_linear.numeric.has_value());
  EXPECT_FALSE(near_linear.disagreement.has_value());
  const double s_sub = std::pow(std::numeric_limits<double>::min(), 1 / 0.99);
  const double left = std::pow(s_sub, 0.01) / 0.01;
  char expected[200];
  std::snprintf(expected, sizeof expected,
                "refused: the last %.3g s of the reaching (%.3g %% of it, by the law's power "
                "|s|^0.99 near 0) lie below |s| = ",
                left, 100 * left / near_linear.analytic);
  const std::string text = numeric_text(near_linear);
  ASSERT_EQ(text.rfind(expected, 0), 0u) << text << "\n" << expected;
  // Where the steps stopped: the first step below s_sub, within one step's fall of it.
  const double stopped = std::strtod(text.c_str() + std::strlen(expected), nullptr);
  EXPECT_LE(stopped, s_sub);
  EXPECT_GT(stopped, 0.9 * s_sub);
  EXPECT_NE(text.find(" is subnormal): doubles hold too few digits there to follow s"),
            std::string::npos);
  expect_row_agrees(adrcsm::PrlParams<double>{.epsilon = 1, .alpha = 0.5}, 1e-300, 1e-9);
  const auto sprl = adrcsm::run::reaching_row("SPRL", adrcsm::SprlParams<double>{}, 1e-5, 100.0);
  EXPECT_EQ(numeric_text(sprl), "not reached within 100 s");
}

// A reach found past t_max is none within t_max: CRL eps = 1 from s0 = 1 reaches 0 at 1 s,
// and a first step of a thousandth of that overshoots a t_max just below it.
TEST(NumericReaching, AReachPastTMaxIsNotReached) {
  using Status = adrcsm::run::NumericReaching::Status;
  const LawConfig crl = adrcsm::CrlParams<double>{.epsilon = 1};
  const auto before = adrcsm::run::numeric_reaching(crl, 1.0, 0.9999);
  EXPECT_EQ(before.status, Status::kNotReached);
  EXPECT_EQ(before.seconds, 0.9999);
  const auto after = adrcsm::run::numeric_reaching(crl, 1.0, 1.0001);
  EXPECT_EQ(after.status, Status::kReached);
  EXPECT_NEAR(after.seconds, 1.0, 1e-12);
}

// An integration that cannot go on says so, with its step count: PRL eps = 1e300 from 1e-5
// reaches 0 at 6.3e-303 s, where the steps fall below t's last digit.
TEST(ReachingRow, GivingUpIsSaidAsSuch) {
  const auto row = adrcsm::run::reaching_row(
      "PRL", adrcsm::PrlParams<double>{.epsilon = 1e300, .alpha = 0.5}, 1e-5, 100.0);
  EXPECT_FALSE(row.numeric.has_value());
  ASSERT_TRUE(row.gave_up_after.has_value());
  EXPECT_GT(*row.gave_up_after, 0);
  EXPECT_EQ(adrcsm::run::numeric_text(row).rfind("integration gave up after ", 0), 0u)
      << adrcsm::run::numeric_text(row);
  EXPECT_NE(adrcsm::run::numeric_text(row).find(" steps (the step no longer advances t = "),
            std::string::npos);
}

}  // namespace
