// Checks a test makes of one law, shared by tests/core/reaching_laws_test.cpp and the files
// of tests/core/laws/.
#pragma once

#include <gtest/gtest.h>

#include "adrcsm/reaching_laws.hpp"
#include "numerics.hpp"

namespace adrcsm_test {

/// The law's finite closed-form reaching time from s0 equals the first crossing of s = 0 by
/// a classic RK4 integration of s' = law(s) (step 1e-5 of the closed form), within rel.
template <class Law>
void expect_closed_form_matches_rk4(const Law& law, double s0, double rel) {
  const auto rt = law.reaching_time(s0);
  ASSERT_EQ(rt.kind, adrcsm::ReachKind::kFinite);
  const double h = rt.seconds * 1e-5;
  const double numeric =
      rk4_crossing_time([&](double s) { return law(s); }, s0, h, 10 * rt.seconds);
  EXPECT_NEAR(rt.seconds, numeric, rel * rt.seconds) << Law::kName << " from s0 = " << s0;
}

}  // namespace adrcsm_test
