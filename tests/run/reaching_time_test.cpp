// run::numeric_reaching_time (src/run/runner.cpp, Boost.Odeint) against each law's closed
// form (sim::reaching_time, include/adrcsm/reaching_time.hpp), two independent
// computations, for every law of AllLaws at the gains its Params default to, from s0 = 6 down
// to the smallest normal numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "run/run.hpp"
#include "sim/any_controller.hpp"
#include "support/type_lists.hpp"

namespace {

template <class Law>
class EveryLawNumeric : public ::testing::Test {};
using Laws = adrcsm_test::TypesOf<adrcsm::AllLaws<double>>;
TYPED_TEST_SUITE(EveryLawNumeric, Laws);

// A finite-time law reaches 0 at its closed-form time, also where s passes through the
// subnormals on the way (BRL from 1e-300 stalled there and was "not reached"); an
// asymptotic law never does, also where its s underflows to 0 (SPRL from 1e-300 was
// reported reached at 7.75 s).
TYPED_TEST(EveryLawNumeric, AgreesWithTheClosedFormDownToTheSmallestNormalS0) {
  const adrcsm::sim::LawConfig law = typename TypeParam::Params{};
  const double dbl_min = std::numeric_limits<double>::min();
  for (const double s0 : {6.0, -6.0, 1e-5, 1e-100, 1e-300, -1e-300, 4 * dbl_min}) {
    const auto closed = adrcsm::sim::reaching_time(law, s0);
    const double horizon =
        closed.kind == adrcsm::ReachKind::kFinite ? 10.0 * closed.seconds + 1.0 : 100.0;
    const auto numeric = adrcsm::run::numeric_reaching_time(law, s0, horizon);
    if (closed.kind == adrcsm::ReachKind::kFinite) {
      ASSERT_TRUE(numeric.has_value()) << "s0 = " << s0 << ", closed form " << closed.seconds;
      // From s0 near DBL_MIN the subnormal tail, where s has few digits, is a good part of
      // the time (PRL: sqrt(s) / eps ~ 1e-154 s from DBL_MIN on): 1e-6 there.
      const double rel = std::abs(s0) < 1e-250 ? 1e-6 : 1e-9;
      EXPECT_NEAR(*numeric, closed.seconds, rel * closed.seconds) << "s0 = " << s0;
    } else if (closed.kind == adrcsm::ReachKind::kAsymptotic) {
      EXPECT_FALSE(numeric.has_value()) << "s0 = " << s0 << ": " << *numeric;
    }
  }
}

}  // namespace
