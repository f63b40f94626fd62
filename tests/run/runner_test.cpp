// The runner's numeric reaching time (run::numeric_reaching_time, src/run/runner.cpp) against
// independent closed forms, down to the smallest normal s0.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "adrcsm/reaching_laws.hpp"
#include "run/run.hpp"

namespace {

using adrcsm::run::numeric_reaching_time;

// SPRL and DHRL are linear near 0, so s decays like exp(-k t) and never reaches 0. From a
// tiny s0 the integration runs s through the subnormals to 0 and reports that as the
// reaching time (SPRL from 1e-300: 7.75 s); it must say "not reached" (none), as it does
// from s0 = 6: no finite number is correct. `adrcsm reaching-time` now drops such a time
// (the closed form proves the law asymptotic; tests/app/edge_cases_test.cpp), but a
// [reaching] scenario's table still shows it. DISABLED: this fails today, and the fix
// belongs in src/run/runner.cpp, which is being edited elsewhere; enable it with that fix.
// A cut at the first subnormal s is no fix: CRL and PRL from 1e-300 also pass through the
// subnormals just before their crossing (the next test fails with that cut).
TEST(NumericReachingTime, DISABLED_AsymptoticLawsFromATinyS0NeverReachZero) {
  const adrcsm::sim::LawConfig laws[] = {
      adrcsm::SprlParams<double>{},
      adrcsm::DhrlParams<double>{},
      adrcsm::SprlParams<double>{.epsilon = 1e3, .alpha = 0.5, .delta = 1.0},
      adrcsm::DhrlParams<double>{.k1 = 50.0, .k2 = 1.0, .a = 2.0, .b = 1.0},
  };
  const double dbl_min = std::numeric_limits<double>::min();
  for (const auto& law : laws)
    for (const double s0 : {6.0, 1e-10, 1e-300, -1e-300, 2 * dbl_min, dbl_min}) {
      const auto t = numeric_reaching_time(law, s0, 100.0);
      EXPECT_FALSE(t.has_value()) << "law " << law.index() << ", s0 = " << s0 << ": " << *t;
    }
}

// Finite-time laws from the same tiny s0 keep their reaching time: CRL |s0| / eps and PRL
// |s0|^(1-alpha) / (eps (1-alpha)), by hand. A fix of the test above must keep these.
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
