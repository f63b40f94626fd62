// BRL, the brachistochrone law (include/adrcsm/laws/brl.hpp): Theorem 1's reaching time
// against integration and quadrature, its constant C, and the function B(s) itself.
#include "adrcsm/laws/brl.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "support/law_checks.hpp"
#include "support/numerics.hpp"

namespace adrcsm {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(ReachingTime, BrlTheorem1MatchesIntegrationBelowAndAbove2a) {
  for (double eps : {1.0, 5.0, 100.0})
    for (double a : {0.1, 0.5, 2.0})
      for (double ratio : {0.01, 0.3, 0.999, 1.0, 12.0}) {  // s0 / (2a)
        const double s0 = ratio * 2.0 * a;
        adrcsm_test::expect_closed_form_matches_rk4(Brl<double>({.epsilon = eps, .a = a}), s0,
                                                    2e-5);
        adrcsm_test::expect_closed_form_matches_rk4(Brl<double>({.epsilon = eps, .a = a}), -s0,
                                                    2e-5);
      }
}

TEST(ReachingTime, BrlTheorem1MatchesQuadratureInS) {
  // t_r = int_0^s0 ds / (eps B(s)), with s = r^2 to remove the 1/sqrt(s) singularity, split
  // at 2a where B has its kink: a computation that never uses the cycloid substitution.
  for (double a : {0.1, 0.5, 2.0})
    for (double s0 : {0.05, 0.7, 1.0, 3.0, 9.0}) {
      const double eps = 5.0;
      auto inv = [&](double r) {
        return r == 0.0 ? 1.0 / (eps * std::sqrt(2.0 * a))
                        : 2.0 * r / (eps * brachistochrone(r * r, a));
      };
      const double split = std::sqrt(std::min(s0, 2.0 * a));
      double t = adrcsm_test::romberg(inv, 0.0, split);
      if (s0 > 2.0 * a)
        t += adrcsm_test::romberg([&](double s) { return 1.0 / (eps * brachistochrone(s, a)); },
                                  2.0 * a, s0);
      const double closed = Brl<double>({.epsilon = eps, .a = a}).reaching_time(s0).seconds;
      EXPECT_NEAR(closed, t, 1e-9 * t) << "a = " << a << ", s0 = " << s0;
    }
}

TEST(ReachingTime, BrlIsBoundedByCOverEpsInsideTheBranch) {
  const Brl<double> law({.epsilon = 7.0, .a = 0.5});
  for (double s0 : {0.001, 0.2, 0.6, 0.99999})
    EXPECT_LT(law.reaching_time(s0).seconds, brl_constant() / 7.0);
  EXPECT_NEAR(law.reaching_time(1.0).seconds, brl_constant() / 7.0, 1e-15);
}

TEST(BrlConstant, AgreesWithRombergInTheOriginalVariable) {
  // C = int_0^pi sin(u) / (sin(u) - u + pi) du; at u = pi the integrand tends to 1/2.
  const double romberg = adrcsm_test::romberg(
      [](double u) { return u == kPi ? 0.5 : std::sin(u) / (std::sin(u) - u + kPi); }, 0.0, kPi);
  EXPECT_NEAR(brl_constant(), romberg, 1e-11);
  // Nine significant digits and more: the project's C, not the paper's stated 1.0507.
  EXPECT_GT(std::abs(brl_constant() - 1.0507), 0.02);
}

TEST(BrlConstant, IsTheReachingTimeFromTwoAAtUnitGain) {
  for (double a : {0.01, 1.0, 30.0})
    EXPECT_NEAR(Brl<double>({.epsilon = 1.0, .a = a}).reaching_time(2.0 * a).seconds,
                brl_constant(), 1e-14);
}

TEST(Brachistochrone, MatchesTheCycloidParameterisation) {
  // s = a (1 + cos u), B = a (sin u - u + pi) for u in (0, pi].
  const double a = 0.7;
  for (double u = 0.01; u <= kPi; u += 0.01) {
    const double s = a * (1.0 + std::cos(u));
    EXPECT_NEAR(brachistochrone(s, a), a * (std::sin(u) - u + kPi), 1e-12) << "u = " << u;
  }
}

TEST(Brachistochrone, IsContinuousWithAKinkAtTwoA) {
  const double a = 0.5, h = 1e-7;
  EXPECT_NEAR(brachistochrone(2 * a, a), kPi * a, 1e-15);
  EXPECT_NEAR(brachistochrone(2 * a - h, a), kPi * a, 1e-6);
  // One-sided slopes: 0 from the left (tan(u/2) at u -> 0), pi/2 from the right.
  const double left = (brachistochrone(2 * a, a) - brachistochrone(2 * a - h, a)) / h;
  const double right = (brachistochrone(2 * a + h, a) - brachistochrone(2 * a, a)) / h;
  EXPECT_NEAR(left, 0.0, 2e-3);
  EXPECT_NEAR(right, kPi / 2, 1e-6);
}

TEST(Brachistochrone, BehavesLikeTwoRootTwoAsNearZero) {
  const double a = 0.5;
  for (double s : {1e-12, 1e-9, 1e-6}) {
    const double ratio = brachistochrone(s, a) / (2.0 * std::sqrt(2.0 * a * s));
    EXPECT_NEAR(ratio, 1.0, 2.0 * s / a) << "s = " << s;
  }
  // Infinite slope at the origin: B(s)/s grows without bound.
  EXPECT_GT(brachistochrone(1e-10, a) / 1e-10, 1e4);
}

TEST(Brachistochrone, IsMonotoneIncreasing) {
  double last = 0.0;
  for (double s = 1e-4; s < 5.0; s += 1e-3) {
    const double b = brachistochrone(s, 0.5);
    EXPECT_GT(b, last) << "s = " << s;
    last = b;
  }
}

}  // namespace
}  // namespace adrcsm
