// run::numeric_reaching_time (src/run/runner.cpp, Boost.Odeint) against each law's closed
// form (sim::reaching_time, include/adrcsm/reaching_time.hpp), two independent
// computations, and run::reaching_row, which reports both.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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
  // The rounded crossing is kept, not lost: SPRL from 1e-300.
  const auto sprl = adrcsm::run::reaching_row("SPRL", adrcsm::SprlParams<double>{}, 1e-300, 100.0);
  ASSERT_TRUE(sprl.rounded_to_zero.has_value());
  EXPECT_GT(*sprl.rounded_to_zero, 0.0);
  EXPECT_EQ(adrcsm::run::numeric_text(sprl).rfind("not reached (s rounded to 0 at ", 0), 0u)
      << adrcsm::run::numeric_text(sprl);
}

}  // namespace

namespace {

// A scan over gains and initial values, every case either agreeing with the closed form
// within kReachingAgreement (0.1 %) or said to be something else: refused or given up with
// a reason, or flagged as a disagreement in the row and its text. None silently wrong.
// (PRL with alpha = 0.99, and PRL at tiny gains, are still flagged, not computed right.)
//
// Grid: per gain g in {1e-300, 1e-200, 1e-100, 1e-10, 1, 1e10, 1e100, 1e200, 1e300} and
// s0 in {1e-300, 1e-150, 1e-5, 6, 1e5, 1e150, 1e300} (+ and - for 6), that is 9 x 8 = 72
// pairs, for CRL (epsilon = g), PRL (epsilon = g, alpha 0.5 and 0.99), ERL (epsilon = g),
// BRL (epsilon = g, a = 0.5) and SPRL (epsilon = g, asymptotic): 6 x 72 = 432 cases, of
// which those whose closed form itself is not a finite positive number are left out.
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
  EXPECT_GT(agreed, cases / 2);
  std::printf("%d cases: %d agree, %d refused or gave up, %d flagged as disagreeing\n", cases,
              agreed, said, flagged);
}

// The case of PRL eps = 1000, alpha = 0.99 from s0 = 6 (closed form 0.1018 s), which was
// "not reached within 2.02 s" with no word of the closed form: now said.
TEST(ReachingRow, SaysWhereItDisagreesWithTheClosedForm) {
  const auto row = adrcsm::run::reaching_row(
      "PRL", adrcsm::PrlParams<double>{.epsilon = 1000, .alpha = 0.99}, 6.0, 100.0);
  ASSERT_EQ(row.kind, ReachKind::kFinite);
  EXPECT_NEAR(row.analytic, std::pow(6.0, 0.01) / (1000 * 0.01), 1e-12);
  const bool agrees = row.numeric && std::abs(*row.numeric - row.analytic) <= 1e-3 * row.analytic;
  if (!agrees && row.refused.empty()) {
    ASSERT_TRUE(row.disagreement.has_value());
    EXPECT_NE(adrcsm::run::numeric_text(row).find(", disagrees with the closed form by "),
              std::string::npos);
  }
  EXPECT_TRUE(agrees || row.disagreement || !row.refused.empty());
}

}  // namespace
