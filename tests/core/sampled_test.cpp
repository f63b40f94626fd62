// The sampled-safe cap (adrcsm/sampled.hpp) and the band analysis (adrcsm/band.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "adrcsm/band.hpp"
#include "adrcsm/controller.hpp"
#include "support/numerics.hpp"
#include "support/table1_laws.hpp"
#include "support/type_lists.hpp"

namespace adrcsm {
namespace {

using adrcsm_test::table1_law;

// |s| from 1e-9 to 1e3 on a geometric grid, both signs.
template <class T>
const std::vector<T> kPoints = adrcsm_test::signed_geometric<T>(1e-9, 1e3, 1.013);

template <class Law>
class EverySafeLaw : public ::testing::Test {};
TYPED_TEST_SUITE(EverySafeLaw, adrcsm_test::LawsInBothPrecisions);

TYPED_TEST(EverySafeLaw, EqualsTheLawWhereOneSampleCannotCross) {
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  int equal = 0, capped = 0;  // over the three sample times (SPRL is never capped at 1e-3)
  for (const T dt : {T(1e-4), T(1e-3), T(1e-2)}) {
    for (const T s : kPoints<T>) {
      const T v = law(s);
      if (std::abs(dt * v) <= std::abs(s)) {
        EXPECT_EQ(sampled_safe_rate(law, s, dt), v) << "s = " << s << ", T = " << dt;
        ++equal;
      } else {
        ++capped;
      }
    }
  }
  EXPECT_GT(equal, 0);
  EXPECT_GT(capped, 0) << "the grid never reaches the region the cap acts in";
}

TYPED_TEST(EverySafeLaw, NeverCarriesSAcrossTheSurfaceInOneSample) {
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  for (const T dt : {T(1e-4), T(1e-3), T(1e-2)})
    for (const T s : kPoints<T>) {
      const T next = s + dt * sampled_safe_rate(law, s, dt);
      EXPECT_TRUE(next == T(0) || std::signbit(next) == std::signbit(s))
          << "s = " << s << " -> " << next << ", T = " << dt;
      EXPECT_LE(std::abs(next), std::abs(s));
    }
}

TYPED_TEST(EverySafeLaw, IsOddSignCorrectAndNeverAsksMoreThanTheLaw) {
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  const T dt = T(1e-3);
  EXPECT_EQ(sampled_safe_rate(law, T(0), dt), T(0));
  for (const T s : kPoints<T>) {
    const T v = sampled_safe_rate(law, s, dt);
    EXPECT_EQ(sampled_safe_rate(law, -s, dt), -v) << "s = " << s;
    EXPECT_LT(s * v, T(0)) << "s = " << s;
    EXPECT_LE(std::abs(v), std::abs(law(s)));
  }
}

TYPED_TEST(EverySafeLaw, IsContinuousEvenWhereTheLawIsNot) {
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  const T dt = T(1e-3);
  // Across s = 0 (where CRL, ERL and Gao jump by 2 eps) the cap is -s / T.
  for (const T h : {T(1e-6), T(1e-8)})
    EXPECT_LE(std::abs(sampled_safe_rate(law, h, dt) - sampled_safe_rate(law, -h, dt)),
              T(2.001) * h / dt);
  // On a fine grid the steps are as small as the law's own (Lipschitz away from 0).
  T worst = T(0);
  const T step = T(1e-5);
  for (T s = T(1e-3); s < T(1); s += step) {
    const T jump = std::abs(sampled_safe_rate(law, s + step, dt) - sampled_safe_rate(law, s, dt));
    const T own = std::abs(law(s + step) - law(s));
    worst = std::max(worst, jump - std::max(own, step / dt));
  }
  EXPECT_LE(worst, T(1e-3)) << "a jump larger than the law's and the cap's own change";
}

TYPED_TEST(EverySafeLaw, TendsToTheLawAsTheSampleTimeGoesToZero) {
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  for (const T s : {T(1e-3), T(-0.02), T(0.7), T(-5)}) {
    T previous = std::numeric_limits<T>::infinity();
    for (T dt = T(1e-1); dt > T(1e-9); dt /= T(10)) {
      const T gap = std::abs(sampled_safe_rate(law, s, dt) - law(s));
      EXPECT_LE(gap, previous) << "s = " << s << ", T = " << dt;
      previous = gap;
    }
    EXPECT_EQ(previous, T(0)) << "s = " << s;
    EXPECT_EQ(sampled_safe_rate(law, s, T(0)), law(s)) << "T = 0 is continuous time";
  }
}

TYPED_TEST(EverySafeLaw, OffIsTheLawBitForBit) {
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  const SampledSafe off(law, false);
  for (const T s : kPoints<T>) {
    EXPECT_EQ(off.sampled(s, T(1e-3)), law(s));
    EXPECT_EQ(held_rate(off, s, T(1e-3)), law(s));
    EXPECT_EQ(held_rate(law, s, T(1e-3)), law(s));
  }
}

// --- The band of the sampled map ------------------------------------------------------------

// A deterministic disturbance in [-D, D] (SplitMix64).
struct Disturbance {
  std::uint64_t state;
  double operator()(double D) {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return D * (2.0 * static_cast<double>(z >> 11) / 9007199254740992.0 - 1.0);
  }
};

TYPED_TEST(EverySafeLaw, KeepsSWithinTDAgainstAnyDisturbanceOnceInside) {
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  const T dt = T(1e-3);
  // Rounding slack of the bound: a few ulps of T D.
  const T slack = T(1) + T(16) * std::numeric_limits<T>::epsilon();
  const std::string name = TypeParam::kName;
  for (const T D : {T(0.5), T(5), T(20)}) {
    // The condition of the band T D: T |law(s)| >= |s| for 0 < |s| <= T D (docs/maths.md).
    bool condition = true;
    for (T s = T(1e-6) * D * dt; s <= dt * D; s *= T(1.01)) condition &= dt * std::abs(law(s)) >= s;
    condition &= dt * std::abs(law(dt * D)) >= dt * D;
    // It holds for these gains except where the docs say it does not: a law that reaches 0
    // only asymptotically (SPRL, DHRL) is linear near 0, here with T * slope < 1; PRL needs
    // T D <= (eps T)^2 = 0.01.
    const bool asymptotic = law.reaching_time(T(1)).kind == ReachKind::kAsymptotic;
    const bool expected = !(asymptotic || (name == "PRL" && D == T(20)));
    ASSERT_EQ(condition, expected) << name << ", D = " << D;
    if (!condition) continue;
    Disturbance d{42};
    T s = T(3);
    long inside_from = -1;
    for (long k = 0; k < 20000; ++k) {
      s = s + dt * (sampled_safe_rate(law, s, dt) + T(d(static_cast<double>(D))));
      if (inside_from < 0 && std::abs(s) <= dt * D) inside_from = k;
      if (inside_from >= 0) {
        EXPECT_LE(std::abs(s), dt * D * slack) << "k = " << k;
      }
    }
    EXPECT_GE(inside_from, 0) << "D = " << D;
    // The constant disturbance D attains the bound: the map rests at s = T D.
    const auto band = analyse_band(SampledSafe(law), dt, D, T(3));
    EXPECT_EQ(band.settling, Settling::kPoint) << settling_key(band.settling);
    EXPECT_NEAR(band.band, dt * D, T(8) * std::numeric_limits<T>::epsilon() * dt * D)
        << "D = " << D;
  }
}

template <class F>
SampledBand<double> iterated(const F& map, double s0) {
  return iterate_band(map, s0);
}

TEST(Band, CrlClosedFormAgreesWithIteration) {
  const Crl<double> law({.epsilon = 100});
  for (const double s0 : {1.01234, -0.4567, 6.0 + 0.3e-1 * 0.37}) {
    const auto closed = analyse_band(law, 1e-3, 0.0, s0);
    const auto iter = iterated(SampledMap<Crl<double>>{law, 1e-3}, s0);
    ASSERT_EQ(closed.method, BandMethod::kClosedForm);
    EXPECT_EQ(iter.method, BandMethod::kIterated);
    EXPECT_EQ(closed.cycle, 2);
    EXPECT_EQ(iter.cycle, 2);
    EXPECT_NEAR(closed.band, iter.band, 1e-9 * closed.band) << "s0 = " << s0;
    // The map steps down by eps T to r = s0 - n eps T in (0, eps T]: n = ceil(|s0| / eps T) - 1.
    EXPECT_EQ(closed.samples_to_band, static_cast<long>(std::ceil(std::abs(s0) / 0.1)) - 1);
    EXPECT_GE(closed.band, 0.05 - 1e-12);  // in [eps T / 2, eps T)
    EXPECT_LT(closed.band, 0.1);
  }
}

TEST(Band, PrlClosedFormAgreesWithIteration) {
  for (const double alpha : {0.3, 0.5, 0.7}) {
    const Prl<double> law({.epsilon = 100, .alpha = alpha});
    for (const double dt : {1e-4, 1e-3}) {
      const auto closed = analyse_band(law, dt, 0.0, 1.0);
      const auto iter = iterated(SampledMap<Prl<double>>{law, dt}, 1.0);
      EXPECT_EQ(closed.method, BandMethod::kClosedForm);
      EXPECT_EQ(iter.cycle, 2) << "alpha = " << alpha << ", T = " << dt;
      EXPECT_NEAR(closed.band, iter.band, 1e-9 * closed.band) << "alpha = " << alpha;
    }
  }
}

TEST(Band, GaoClosedFormAgreesWithIterationWithAndWithoutALoad) {
  const Gao<double> law({.epsilon = 100, .q = 10});
  const double dt = 1e-3, w = 100 * dt / (2 - 10 * dt);
  for (const double d : {0.0, 0.3, -0.3}) {
    const auto closed = analyse_band(law, dt, d, 2.0);
    const auto iter = iterated(SampledMap<Gao<double>>{law, dt, d}, 2.0);
    ASSERT_EQ(closed.method, BandMethod::kClosedForm) << "d = " << d;
    EXPECT_NEAR(closed.band, std::abs(d) / 10 + w, 1e-15);
    EXPECT_EQ(iter.cycle, 2) << "d = " << d;
    EXPECT_NEAR(closed.band, iter.band, 1e-9 * closed.band) << "d = " << d;
  }
  // Beyond |d| / q < w the 2-cycle does not exist: the band is iterated.
  EXPECT_EQ(analyse_band(law, dt, 5.0, 2.0).method, BandMethod::kIterated);
}

TEST(Band, BrlCycleSolvesTheTwoCycleEquation) {
  // The symmetric 2-cycle of s[k+1] = s[k] - T eps B(s[k]) satisfies 2 s = T eps B(s).
  for (const double eps : {30.0, 100.0}) {
    const Brl<double> law({.epsilon = eps, .a = 0.5});
    const double dt = 1e-3;
    double lo = 1e-12, hi = 1.0;  // 2s - T eps B(s) < 0 at lo, > 0 at hi
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (2 * mid - dt * eps * brachistochrone(mid, 0.5) < 0 ? lo : hi) = mid;
    }
    const auto band = analyse_band(law, dt, 0.0, 1.0);
    EXPECT_EQ(band.method, BandMethod::kIterated);
    EXPECT_EQ(band.cycle, 2);
    EXPECT_NEAR(band.band, lo, 1e-12) << "eps = " << eps;
  }
}

TEST(Band, LinearLawsConvergeToTheSurfaceAndToAPointUnderALoad) {
  const Sprl<double> law({.epsilon = 100, .alpha = 0.5, .delta = 0.5});
  const auto nominal = analyse_band(law, 1e-3, 0.0, 1.0);
  EXPECT_EQ(nominal.settling, Settling::kSurface);
  EXPECT_EQ(nominal.band, 0.0);
  // Inside the linear band s' = -kappa s + d rests at s = d / kappa, kappa = eps / sqrt(delta).
  const double kappa = 100 / std::sqrt(0.5);
  const auto loaded = analyse_band(law, 1e-3, 2.0, 1.0);
  EXPECT_EQ(loaded.settling, Settling::kPoint);
  EXPECT_NEAR(loaded.band, 2.0 / kappa, 1e-12);
}

TEST(Band, AnUnstableSampledMapIsReportedAsDiverged) {
  // T * slope = 1e-2 * (1 * 1 + 100 * 5) > 2 near 0, and sinh grows: the map blows up.
  const Dhrl<double> law({.k1 = 1, .k2 = 100, .a = 1, .b = 5});
  const auto b = analyse_band(law, 1e-2, 0.0, 1.0);
  EXPECT_EQ(b.settling, Settling::kDiverged);
  EXPECT_TRUE(std::isnan(b.band));
  // The cap never lets one sample cross, so the safe law cannot diverge.
  EXPECT_EQ(analyse_band(SampledSafe(law), 1e-2, 0.0, 1.0).settling, Settling::kSurface);
}

TEST(Band, BrentFindsTheExactPeriodOfAnyCycle) {
  // s -> (s + 3) mod 7 on 1..7: a cycle of 7 samples through every value, band 7.
  const auto rotate = [](double s) { return std::fmod(s + 2.0, 7.0) + 1.0; };
  const auto b = iterate_band(rotate, 1.0);
  EXPECT_EQ(b.settling, Settling::kCycle);
  EXPECT_EQ(b.cycle, 7);
  EXPECT_EQ(b.band, 7.0);
  EXPECT_EQ(b.samples_to_band, 0);
}

TEST(Band, AnOrbitThatNeverSettlesWithinTheBudgetSaysSo) {
  const auto slow = [](double s) { return s * (1 - 1e-9); };
  const auto b = iterate_band(slow, 1.0, BandOptions{.max_samples = 1000});
  EXPECT_EQ(b.settling, Settling::kNotSettled);
  EXPECT_TRUE(std::isnan(b.band));
}

// --- Where the map does not do what a closed form or a band would say (review findings) ---

TEST(Band, AnOrbitThatDriftsAwayIsNotBounded) {
  // |d| = 150 > eps = 100: one sample crosses, then s runs off by 0.05 a sample for ever.
  const Crl<double> law({.epsilon = 100});
  const auto b = analyse_band(law, 1e-3, -150.0, 6.0, {.max_samples = 100000});
  EXPECT_EQ(b.settling, Settling::kNotSettled) << settling_key(b.settling) << " " << b.band;
  EXPECT_TRUE(std::isnan(b.band));
  EXPECT_GE(b.samples, 100000);
}

TEST(Band, AnOrbitStillConvergingAtTheEndOfTheBudgetIsNotBounded) {
  // Found by fuzz_band: SPRL at eps = 2 decays by 1 - T eps / sqrt(delta) = 0.9972 a sample,
  // monotonically; within 1e4 samples it neither repeats nor crosses, and its last quarter
  // is smaller than the one before. It was reported "bounded" with the budget's last |s|.
  const Sprl<double> law({.epsilon = 2, .alpha = 0.5, .delta = 0.5});
  for (const long budget : {1000L, 10000L}) {
    const auto b = analyse_band(SampledSafe(law), 1e-3, 0.0, 1.0, {.max_samples = budget});
    EXPECT_NE(b.settling, Settling::kBounded) << budget << ": " << b.band;
  }
  EXPECT_EQ(analyse_band(SampledSafe(law), 1e-3, 0.0, 1.0).settling, Settling::kSurface);
  // A quasi-periodic orbit of steady amplitude is bounded: CRL under a load of 10 sqrt(3).
  const auto q = analyse_band(Crl<double>({.epsilon = 100}), 1e-3, 10 * std::sqrt(3.0), 6.0,
                              {.max_samples = 100000});
  EXPECT_EQ(q.settling, Settling::kBounded);
  EXPECT_NEAR(q.band, 1e-3 * (100 + 10 * std::sqrt(3.0)), 1e-3 * q.band);
}

TEST(Band, AKnifeEdgeIsFlaggedAndTheGenericOrbitsBandReported) {
  // PRL from s0 = 4 (eps T / 2)^2 = 0.01: one sample lands exactly on s = 0; from s0 nudged
  // by 1e-7 the orbit settles into the closed form's 2-cycle, which is reported, flagged.
  const Prl<double> prl({.epsilon = 100, .alpha = 0.5});
  const auto p = analyse_band(prl, 1e-3, 0.0, 0.01);
  EXPECT_TRUE(p.knife_edge);
  EXPECT_EQ(p.settling, Settling::kCycle);
  EXPECT_EQ(p.method, BandMethod::kClosedForm);
  EXPECT_DOUBLE_EQ(p.band, 0.0025);
  // The case: eps 100, alpha 0.5, T = 0.01 from s0 = 1 (band 0.25 from 1.0000001).
  const auto q = analyse_band(prl, 1e-2, 0.0, 1.0);
  EXPECT_TRUE(q.knife_edge);
  EXPECT_DOUBLE_EQ(q.band, 0.25);
  // Gao from s0 = eps T / (1 - q T) lands on s = 0 too (exact in binary: T = 2^-10).
  const Gao<double> gao({.epsilon = 128, .q = 64});
  const auto g = analyse_band(gao, 1.0 / 1024, 0.0, 0.125 / (1 - 0.0625));
  EXPECT_TRUE(g.knife_edge);
  EXPECT_EQ(g.settling, Settling::kCycle) << g.band;
  EXPECT_DOUBLE_EQ(g.band, 0.125 / (2 - 0.0625));
  // Away from the edge nothing is flagged; a surface every nearby orbit reaches is no edge.
  EXPECT_FALSE(analyse_band(prl, 1e-3, 0.0, 0.0123).knife_edge);
  const auto safe = analyse_band(SampledSafe(prl), 1e-3, 0.0, 0.01);
  EXPECT_EQ(safe.settling, Settling::kSurface);
  EXPECT_FALSE(safe.knife_edge);
  const auto zoh = analyse_band(prl, HeldSample<double>{1e-2, 30.0, 0.0}, 0.0, 1.0);
  EXPECT_FALSE(zoh.settling == Settling::kSurface && !zoh.knife_edge) << "the zoh map too";
}

TEST(Band, FloatClosedFormsAreReachedOnTheFloatMap) {
  for (const float alpha : {0.3f, 0.5f, 0.7f, 0.9f})
    for (const float eps : {10.0f, 100.0f, 1000.0f}) {
      const Prl<float> law({.epsilon = eps, .alpha = alpha});
      const auto b = analyse_band(law, 1e-3f, 0.0f, 1.0f, {.max_samples = 100000});
      EXPECT_GE(b.samples_to_band, 0) << "alpha " << alpha << ", eps " << eps;
      EXPECT_GE(b.samples, 0);
    }
}

TEST(Band, AStepBelowTheResolutionOfSIsStalledNotAPoint) {
  const Crl<double> crl({.epsilon = 100});
  EXPECT_EQ(analyse_band(SampledSafe(crl), 1e-300, 0.0, 6.0).settling, Settling::kStalled);
  EXPECT_EQ(analyse_band(crl, 1e-3, 0.0, 1e300).settling, Settling::kStalled);
  const Brl<double> brl({.epsilon = 1e-300, .a = 0.5});
  EXPECT_EQ(analyse_band(brl, 1e-3, 0.0, 6.0).settling, Settling::kStalled);
  // A true balance is a point: SPRL's law meets the load at d / kappa.
  EXPECT_EQ(analyse_band(Sprl<double>({.epsilon = 100}), 1e-3, 2.0, 1.0).settling,
            Settling::kPoint);
}

TEST(Band, TheBudgetBoundsEveryPass) {
  const auto slow = [](double s) { return s * (1 - 1e-9); };
  for (const long budget : {10L, 1000L, 100000L}) {
    const auto b = iterate_band(slow, 1.0, {.max_samples = budget});
    EXPECT_LE(b.samples, 3 * budget + 2) << budget;
    EXPECT_GE(b.samples, budget);
  }
}

TEST(Band, ANonFiniteStartDiverges) {
  const auto id = [](double s) { return s; };
  EXPECT_EQ(iterate_band(id, std::numeric_limits<double>::infinity()).settling,
            Settling::kDiverged);
  EXPECT_EQ(iterate_band(id, std::nan("")).settling, Settling::kDiverged);
}

// --- In the controller ----------------------------------------------------------------------

TEST(SampledSafeController, TakesTheSampleTimeFromUpdate) {
  // With e3 known and b0 = b the command asks for s' = safe(s): at s far inside the cap's
  // region, with e2 = 0, the step lands on the surface of the zoh map, v = -s / G with
  // G = dt (1 + c1 dt / 2), so the unsaturated command is (c1 e2 + xd'' + e3 + s / G) / b0.
  const Brl<double> brl({.epsilon = 100, .a = 0.5});
  SlidingModeController ctl({.c1 = 30}, SampledSafe(brl), ModelObserver<double>{});
  const Reference<double> r{1e-6, 0.0, 0.0};
  const Measurement<double> m{0.0, 0.0, 0.0};
  for (const double dt : {1e-3, 1e-4}) {
    const double s = 30 * 1e-6;
    ASSERT_GT(dt * std::abs(brl(s)), s);
    ctl.reset();
    EXPECT_DOUBLE_EQ(ctl.update(r, m, dt), s / (dt * (1 + 30 * dt / 2)));
    EXPECT_DOUBLE_EQ(ctl.evaluate(r, m).state.u, -brl(s)) << "no dt: the continuous law";
  }
}

TEST(SampledSafeController, LandsTheDoubleIntegratorOnTheSurfaceInOneSample) {
  // The error system of x1'' = u with e3 = 0: under the command held over dt, e1 and e2 move
  // exactly as e1 + e2 dt - a dt^2 / 2 and e2 - a dt (a = x1'' = u). Inside the cap (here
  // far inside: s tiny against dt |law(s)|) the controller's step takes s to 0 in one sample,
  // e2 != 0 included, to rounding.
  const Brl<double> brl({.epsilon = 100, .a = 0.5});
  for (const double c1 : {1.0, 30.0, 150.0}) {
    for (const double dt : {1e-4, 1e-3, 1e-2}) {
      SlidingModeController ctl({.c1 = c1}, SampledSafe(brl), ModelObserver<double>{});
      const double e1 = 2e-6, e2 = -1e-5;  // s = c1 e1 + e2
      const double u = ctl.update({e1, e2, 0.0}, {0.0, 0.0, 0.0}, dt);
      const double e1n = e1 + e2 * dt - u * dt * dt / 2, e2n = e2 - u * dt;
      const double s = c1 * e1 + e2;
      ASSERT_GT(dt * std::abs(brl(s)), std::abs(s));
      EXPECT_NEAR(c1 * e1n + e2n, 0.0, 1e-15) << "c1 = " << c1 << ", dt = " << dt;
    }
  }
}

}  // namespace
}  // namespace adrcsm
