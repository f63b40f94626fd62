// The sampled forms of adrcsm/sampled.hpp on the loop's one-step map: the cap with its slope
// limit and layer, and the implicit (backward-Euler) step, for every law in float and double.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "adrcsm/controller.hpp"
#include "support/numerics.hpp"
#include "support/table1_laws.hpp"
#include "support/type_lists.hpp"

namespace adrcsm {
namespace {

using adrcsm_test::table1_law;

// |s| from 1e-7 to 1e2 on a geometric grid, both signs.
template <class T>
const std::vector<T> kPoints = adrcsm_test::signed_geometric<T>(1e-7, 1e2, 1.07);

// The held samples every property is checked over: the Euler map and the zoh map at two
// surface slopes, at 10 kHz, 1 kHz and 100 Hz, with e2 of either sign.
template <class T>
std::vector<HeldSample<T>> samples() {
  std::vector<HeldSample<T>> out;
  for (const T dt : {T(1e-4), T(1e-3), T(1e-2)}) {
    out.push_back({dt, T(0), T(0)});
    for (const T c1 : {T(1), T(30)})
      for (const T e2 : {T(0), T(0.3), T(-2)}) out.push_back({dt, c1, e2});
  }
  return out;
}

// The sampled forms: the deadbeat cap, the slope-limited cap everywhere and within a layer,
// and the implicit step.
template <class T>
std::vector<SampledParams<T>> forms() {
  const T inf = std::numeric_limits<T>::infinity();
  return {{.safe = true},
          {.safe = true, .kappa = T(150), .layer = inf},
          {.safe = true, .kappa = T(150), .layer = T(1e-3)},
          {.discretization = LawDiscretization::kImplicit}};
}

template <class Law>
class EverySampledForm : public ::testing::Test {};
TYPED_TEST_SUITE(EverySampledForm, adrcsm_test::LawsInBothPrecisions);

TYPED_TEST(EverySampledForm, NeverCarriesSAcrossTheSurfaceOfItsMap) {
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  for (const auto& form : forms<T>())
    for (const auto& h : samples<T>())
      for (const T s : kPoints<T>) {
        const T p = s - h.drift();
        const T next = h.next_s(s, sampled_rate(law, s, h, form));
        EXPECT_TRUE(next == T(0) || std::signbit(next) == std::signbit(p))
            << "s = " << s << ", p = " << p << " -> " << next << ", dt = " << h.dt
            << ", c1 = " << h.c1;
        EXPECT_LE(std::abs(next), std::abs(p) * (T(1) + 4 * std::numeric_limits<T>::epsilon()));
      }
}

TYPED_TEST(EverySampledForm, TheCapNeverCarriesSItselfAcrossEvenWhereTheDriftWould) {
  // p = s - h e2 may lie across the surface from s (|e2| > |s| / h); the cap then lands.
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  for (const auto& form : forms<T>()) {
    if (!form.safe) continue;
    for (const auto& h : samples<T>())
      for (const T s : kPoints<T>) {
        const T next = h.next_s(s, sampled_rate(law, s, h, form));
        const T tiny = T(16) * std::numeric_limits<T>::epsilon() * std::abs(s - h.drift());
        EXPECT_TRUE(std::abs(next) <= tiny || std::signbit(next) == std::signbit(s))
            << "s = " << s << ", e2 = " << h.e2 << " -> " << next << ", dt = " << h.dt;
      }
  }
}

TYPED_TEST(EverySampledForm, IsOddInSAndE2) {
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  for (const auto& form : forms<T>())
    for (const auto& h : samples<T>())
      for (const T s : kPoints<T>) {
        const HeldSample<T> mirror{h.dt, h.c1, -h.e2};
        EXPECT_EQ(sampled_rate(law, -s, mirror, form), -sampled_rate(law, s, h, form))
            << "s = " << s << ", e2 = " << h.e2;
      }
}

TYPED_TEST(EverySampledForm, TendsToItsContinuousLawAsTheSampleTimeGoesToZero) {
  // The law itself, except for the cap with a finite kappa and no layer: its continuous law
  // is -sgn(s) min(|law(s)|, kappa |s|), a law of its own (with a finite layer the slope
  // limit acts only within it, and these s lie outside).
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  for (const auto& form : forms<T>())
    for (const T s : {T(1e-2), T(-0.3), T(0.7), T(-5)}) {
      const bool limited = form.safe && std::isinf(form.layer) && std::isfinite(form.kappa);
      const T expected =
          limited ? -sgn(s) * std::min(std::abs(law(s)), form.kappa * std::abs(s)) : law(s);
      // The cap equals it once dt is small enough; the implicit step's distance to the law
      // is O(dt): both are within 1e-3 of |law(s)| at dt = 1e-8 (float: 1e-2 at 1e-6, where
      // the step is still a thousand ulps of s).
      const bool single = std::is_same_v<T, float>;
      const T dt = single ? T(1e-6) : T(1e-8);
      const T v = sampled_rate(law, s, HeldSample<T>{dt, T(30), T(0.5)}, form);
      EXPECT_NEAR(v, expected, (single ? T(1e-2) : T(1e-3)) * std::abs(expected)) << "s = " << s;
      EXPECT_EQ(sampled_rate(law, s, HeldSample<T>{}, form), law(s)) << "dt = 0";
    }
}

TYPED_TEST(EverySampledForm, TheImplicitStepAsksTheLawAtTheSampleItLandsOn) {
  // v = law(s[k+1]) wherever s[k+1] != 0 (the defining equation of backward Euler); where it
  // lands on the surface (|p| <= G law(0+), a law that jumps at 0), |v| <= law(0+).
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  const SampledParams<T> implicit{.discretization = LawDiscretization::kImplicit};
  const T tol = std::is_same_v<T, float> ? T(2e-3) : T(1e-9);
  const T jump = std::abs(law(std::numeric_limits<T>::min()));
  int inside = 0;
  for (const auto& h : samples<T>())
    for (const T s : kPoints<T>) {
      const T v = sampled_rate(law, s, h, implicit);
      const T next = h.next_s(s, v);
      const T p = s - h.drift();
      if (std::abs(p) <= h.gain() * jump) {
        EXPECT_LE(std::abs(v), jump * (T(1) + 4 * std::numeric_limits<T>::epsilon()));
      } else if (std::abs(next) > T(1e-3) * std::abs(p)) {
        // Where the law is not too steep for the resolution of next (near 0 PRL's and BRL's
        // slopes are unbounded): within tol of the law over next's bracket.
        ++inside;
        const T width = T(8) * std::numeric_limits<T>::epsilon() * std::abs(p);
        const T lo = law(next + width), hi = law(next - width);
        EXPECT_TRUE(v >= std::min(lo, hi) - tol * std::abs(v) &&
                    v <= std::max(lo, hi) + tol * std::abs(v))
            << "s = " << s << ", next = " << next << ": v = " << v << ", law(next) = " << law(next);
      }
    }
  EXPECT_GT(inside, 0);
}

TYPED_TEST(EverySampledForm, TheCapWithinItsLayerStepsAtMostKappaTimesTheDistance) {
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  const T kappa = T(150), layer = T(1e-3);
  for (const auto& h : samples<T>())
    for (const T s : kPoints<T>) {
      const T p = s - h.drift();
      const T m = std::abs(p);
      const T v = capped_rate(law, s, h, kappa, layer);
      const T k = std::min(kappa * h.dt, T(1));
      const T slack = T(1) + 8 * std::numeric_limits<T>::epsilon();
      if (std::signbit(p) != std::signbit(s)) {
        // The drift alone would carry s across: the cap lands p (and so s) on the surface.
        if (v != law(s)) {
          EXPECT_LE(std::abs(h.next_s(s, v)), T(16) * std::numeric_limits<T>::epsilon() * m)
              << "s = " << s;
        }
      } else if (m <= layer) {
        EXPECT_LE(std::abs(h.gain() * v), k * m * slack) << "s = " << s;
      } else if (v != law(s)) {
        // Outside the layer a capped step lands on its edge, or on (1 - k) p if that is nearer
        // the surface.
        const T next = std::abs(h.next_s(s, v));
        EXPECT_NEAR(next, std::min(layer, (T(1) - k) * m),
                    T(16) * std::numeric_limits<T>::epsilon() * m)
            << "s = " << s;
      }
    }
}

TYPED_TEST(EverySampledForm, TheDeadbeatCapIsTheLayerZeroOrAnyKappaTAtLeastOne) {
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  const T inf = std::numeric_limits<T>::infinity();
  for (const auto& h : samples<T>())
    for (const T s : kPoints<T>) {
      const T deadbeat = capped_rate(law, s, h);
      EXPECT_EQ(capped_rate(law, s, h, T(150), T(0)), deadbeat);
      EXPECT_EQ(capped_rate(law, s, h, T(2) / h.dt, inf), deadbeat);
      EXPECT_EQ(capped_rate(law, s, h, T(10) / h.dt, T(1e-3)), deadbeat);
    }
}

TYPED_TEST(EverySampledForm, OnTheEulerMapTheDeadbeatCapIsTheSampledSafeRate) {
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  for (const T dt : {T(1e-4), T(1e-3), T(1e-2)})
    for (const T s : kPoints<T>) {
      // |dt v| <= |s| with v = law(s) where that holds, and -s / dt moved toward 0 else.
      const T v = law(s);
      T expected = -s / dt;
      while (std::abs(dt * expected) > std::abs(s)) expected = std::nextafter(expected, T(0));
      if (std::abs(dt * v) <= std::abs(s)) expected = v;
      EXPECT_EQ(sampled_safe_rate(law, s, dt), expected) << "s = " << s;
      EXPECT_EQ(capped_rate(law, s, HeldSample<T>{dt, T(0), T(0)}), expected);
    }
}

TYPED_TEST(EverySampledForm, OffIsTheLawBitForBitOnEveryMap) {
  using T = typename TypeParam::Scalar;
  const auto law = table1_law<TypeParam>();
  const SampledSafe off(law, SampledParams<T>{});
  for (const auto& h : samples<T>())
    for (const T s : kPoints<T>) EXPECT_EQ(held_rate(off, s, h), law(s));
}

// --- Closed forms and the solver against independent computations ---------------------------

TEST(ImplicitStep, CrlIsTheDeadbeatCapOnTheEulerMap) {
  // Backward Euler of s' = -eps sgn(s): s[k+1] = sgn(s) max(|s| - eps T, 0), which is the cap
  // with kappa T = 1 (Acary and Brogliato 2010). The same map, bit for bit.
  for (const double dt : {1e-4, 1e-3, 1e-2}) {
    const Crl<double> crl({.epsilon = 100});
    const HeldSample<double> h{dt, 0.0, 0.0};
    for (const double s : kPoints<double>)
      EXPECT_EQ(implicit_rate(crl, s, h), capped_rate(crl, s, h)) << "s = " << s;
  }
}

TEST(ImplicitStep, CrlIsTheDeadbeatCapOnTheZohMapWhereTheDriftKeepsTheSide) {
  // With the drift h e2, p = s - h e2: the two agree wherever p keeps the side of s (the law
  // at s is the law at p) or lands within G eps of the surface.
  const Crl<double> crl({.epsilon = 100});
  int compared = 0;
  for (const auto& h : samples<double>())
    for (const double s : kPoints<double>) {
      const double p = s - h.drift();
      if (std::signbit(p) != std::signbit(s) && std::abs(p) >= h.gain() * 100) continue;
      ++compared;
      EXPECT_EQ(implicit_rate(crl, s, h), capped_rate(crl, s, h)) << "s = " << s;
    }
  EXPECT_GT(compared, 1000);
}

TEST(ImplicitStep, PrlWithAlphaOneHalfSolvesItsQuadratic) {
  // z = m - G eps sqrt(z) on z > 0: sqrt(z) = (-G eps + sqrt((G eps)^2 + 4 m)) / 2 (written
  // without the cancellation as 2 m / (G eps + sqrt(...))), so that v = -eps sqrt(z) sgn(p).
  // The root search never sees this form.
  const double eps = 100;
  const Prl<double> prl({.epsilon = eps, .alpha = 0.5});
  for (const auto& h : samples<double>())
    for (const double s : kPoints<double>) {
      const double p = s - h.drift(), G = h.gain(), m = std::abs(p);
      const double r = 2 * m / (G * eps + std::sqrt(G * eps * G * eps + 4 * m));
      const double expected = -eps * r * (p > 0 ? 1 : -1);
      EXPECT_NEAR(implicit_rate(prl, s, h), expected, 1e-9 * std::abs(expected) + 1e-300)
          << "s = " << s << ", dt = " << h.dt;
    }
}

TEST(ImplicitStep, GaoIsItsAffineRootAndSprlItsLinearOneInsideDelta) {
  // Gao: z (1 + G q) = m - G eps. SPRL inside |z| <= delta: z (1 + G eps delta^(alpha-1)) = m.
  const Gao<double> gao({.epsilon = 100, .q = 10});
  const Sprl<double> sprl({.epsilon = 100, .alpha = 0.5, .delta = 0.5});
  for (const auto& h : samples<double>())
    for (const double s : kPoints<double>) {
      const double p = s - h.drift(), G = h.gain(), m = std::abs(p);
      const double sign = p > 0 ? 1 : -1;
      if (m > G * 100) {
        const double z = (m - G * 100) / (1 + G * 10);
        EXPECT_NEAR(implicit_rate(gao, s, h), -(10 * z + 100) * sign, 1e-12 * (10 * z + 100));
      }
      const double slope = 100 / std::sqrt(0.5);
      const double z = m / (1 + G * slope);
      if (z <= 0.5) {
        EXPECT_NEAR(implicit_rate(sprl, s, h), -slope * z * sign, 1e-9 * slope * z + 1e-300)
            << "s = " << s;
      }
    }
}

// A law that counts its evaluations: the root search is bounded.
struct CountingBrl {
  using Scalar = double;
  using Params = BrlParams<double>;
  static constexpr const char* kName = "BRL";
  Brl<double> brl{{.epsilon = 100, .a = 0.5}};
  mutable long calls = 0;
  double operator()(double s) const noexcept {
    ++calls;
    return brl(s);
  }
  ReachingTime<double> reaching_time(double s0) const noexcept { return brl.reaching_time(s0); }
  const Params& params() const noexcept { return brl.params(); }
};

TEST(ImplicitStep, TheRootSearchIsBoundedAndUsuallyShort) {
  const CountingBrl law;
  long worst = 0, total = 0, n = 0;
  for (const auto& h : samples<double>())
    for (const double s : kPoints<double>) {
      law.calls = 0;
      (void)implicit_rate(law, s, h);
      worst = std::max(worst, law.calls);
      total += law.calls;
      ++n;
    }
  EXPECT_LE(worst, kImplicitMaxIterations + 3);
  EXPECT_LE(total / n, 40) << "mean evaluations per step";
}

TEST(SampledParams, RefusesTheCapWithTheImplicitStepAndABadKappaOrLayer) {
  EXPECT_FALSE(SampledParams<double>{}.validate());
  const auto both =
      SampledParams<double>{.safe = true, .discretization = LawDiscretization::kImplicit};
  EXPECT_STREQ(both.validate().name, "sampled_safe");
  EXPECT_EQ(to_string(SampledParams<double>{.safe = true, .kappa = 0}.validate()),
            "sampled law: kappa = 0 is outside the allowed range (0, inf]");
  EXPECT_EQ(to_string(SampledParams<double>{.safe = true, .layer = -1}.validate()),
            "sampled law: layer = -1 is outside the allowed range [0, inf]");
  EXPECT_FALSE(
      (SampledParams<double>{.safe = true, .layer = std::numeric_limits<double>::infinity()}
           .validate()));
}

TEST(NoiseLayer, IsHalfTheStepsAndThreeSdsOfTheNoiseInS) {
  EXPECT_EQ(noise_layer(30.0, SensorNoise<double>{}), 0.0);
  EXPECT_DOUBLE_EQ(noise_layer(30.0, SensorNoise<double>{.y_step = 1e-4}), 1.5e-3);
  EXPECT_DOUBLE_EQ(noise_layer(30.0, SensorNoise<double>{.y_dot_sd = 1e-4}), 3e-4);
  // Independent Gaussian parts add in quadrature: 3 sqrt((30 * 1e-5)^2 + (4e-4)^2) = 1.5e-3.
  EXPECT_DOUBLE_EQ(noise_layer(30.0, SensorNoise<double>{.y_sd = 1e-5, .y_dot_sd = 4e-4}), 1.5e-3);
  EXPECT_EQ(recommended_kappa(30.0), 150.0);
}

}  // namespace
}  // namespace adrcsm
