// The runner's numeric reaching time (run::numeric_reaching_time, src/run/reaching.cpp) against
// independent closed forms, down to the smallest normal s0.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "adrcsm/reaching_laws.hpp"
#include "run/run.hpp"

namespace {

using adrcsm::run::numeric_reaching_time;

// Finite-time laws from a tiny s0 keep their reaching time: CRL |s0| / eps and PRL
// |s0|^(1-alpha) / (eps (1-alpha)), by hand. (An asymptotic law's crossing of 0 in the
// subnormals, which numeric_reaching_time cannot tell from these, is reaching_row's to
// reject: tests/run/reaching_time_test.cpp.)
TEST(NumericReachingTime, FiniteTimeLawsFromATinyS0MatchTheirClosedForms) {
  for (const double s0 : {1e-300, -1e-300, 1e-307, std::numeric_limits<double>::min()}) {
    const auto crl = numeric_reaching_time(adrcsm::CrlParams<double>{.epsilon = 4.0}, s0, 1.0);
    ASSERT_TRUE(crl.has_value()) << s0;
    EXPECT_NEAR(*crl, std::abs(s0) / 4.0, 1e-9 * std::abs(s0) / 4.0) << s0;
    const auto prl =
        numeric_reaching_time(adrcsm::PrlParams<double>{.epsilon = 2.0, .alpha = 0.5}, s0, 1.0);
    ASSERT_TRUE(prl.has_value()) << s0;
    const double expected = std::sqrt(std::abs(s0)) / (2.0 * 0.5);
    EXPECT_NEAR(*prl, expected, 1e-6 * expected) << s0;
  }
}

}  // namespace
