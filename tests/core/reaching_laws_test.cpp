#include "adrcsm/reaching_laws.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <tuple>
#include <type_traits>

#include "adrcsm/band.hpp"
#include "support/law_checks.hpp"
#include "support/numerics.hpp"
#include "support/type_lists.hpp"

namespace adrcsm {
namespace {

// --- One property over every law ---------------------------------------------------------

// The properties below are checked on each law with its default parameters (Law{}), which
// are those of docs/scenarios.md.
template <class Law>
Law make_law() {
  return Law{};
}

template <class Law>
class EveryLaw : public ::testing::Test {};
// Every law in double, two in float.
using Laws = adrcsm_test::TypesOf<AllLaws<double>, TypeList<Crl<float>, Brl<float>>>;
TYPED_TEST_SUITE(EveryLaw, Laws);

template <class T>
std::vector<T> sample_points() {
  std::vector<T> out;
  for (int i = -400; i <= 400; ++i) out.push_back(T(0.0237) * static_cast<T>(i));
  for (T tiny : {T(1e-9), T(1e-6), T(1e-3), T(0.4999), T(0.5), T(0.5001), T(0.9999), T(1.0),
                 T(1.0001), T(6.0), T(40.0)}) {
    out.push_back(tiny);
    out.push_back(-tiny);
  }
  return out;
}

TYPED_TEST(EveryLaw, IsOdd) {
  using T = typename TypeParam::Scalar;
  const auto law = make_law<TypeParam>();
  for (T s : sample_points<T>()) EXPECT_EQ(law(-s), -law(s)) << "s = " << s;
}

TYPED_TEST(EveryLaw, PointsTowardTheSurface) {
  using T = typename TypeParam::Scalar;
  const auto law = make_law<TypeParam>();
  EXPECT_EQ(law(T(0)), T(0));
  for (T s : sample_points<T>()) {
    if (s != T(0)) {
      EXPECT_LT(s * law(s), T(0)) << "s = " << s;
    }
  }
}

TYPED_TEST(EveryLaw, IsContinuous) {
  // |law(s + h) - law(s)| shrinks with h at every point, breakpoints included. CRL is
  // discontinuous at 0 by definition and is checked away from it.
  using T = typename TypeParam::Scalar;
  const auto law = make_law<TypeParam>();
  const T h = std::is_same_v<T, float> ? T(1e-4) : T(1e-9);
  const T bound = std::is_same_v<T, float> ? T(1e-2) : T(1e-3);
  for (T s : {T(0.5), T(1.0), T(-1.0), T(0.25), T(3.0)}) {
    EXPECT_NEAR(law(s + h), law(s - h), bound) << "s = " << s;
  }
}

TYPED_TEST(EveryLaw, ReachingTimeIsZeroOnTheSurface) {
  using T = typename TypeParam::Scalar;
  const auto rt = make_law<TypeParam>().reaching_time(T(0));
  EXPECT_EQ(rt.kind, ReachKind::kFinite);
  EXPECT_EQ(rt.seconds, T(0));
}

TYPED_TEST(EveryLaw, ASampleTimeConditionIsOneOfItsParametersTimesTBelowOne) {
  // A law with a condition names one of its own fields, the product grows with T as
  // param * T, and it is violated from 1 on; a law without one is never violated.
  using T = typename TypeParam::Scalar;
  const auto law = make_law<TypeParam>();
  const SampleTimeCondition<T> c = sample_time_condition(law, T(1e-3));
  if (!c.param) {
    for (T dt : {T(1e-6), T(1e-2), T(10), T(1e6)})
      EXPECT_FALSE(sample_time_condition(law, dt).violated()) << TypeParam::kName;
    return;
  }
  bool named = false;
  for_each_field<typename TypeParam::Params>(
      [&](const auto& f) { named = named || std::string(f.name) == c.param; });
  EXPECT_TRUE(named) << c.param;
  const T at_one = T(1e-3) / c.value;  // the sample time of product 1
  EXPECT_NEAR(sample_time_condition(law, T(2e-3)).value, T(2) * c.value, T(1e-6) * c.value);
  EXPECT_FALSE(sample_time_condition(law, at_one * T(0.99)).violated());
  EXPECT_TRUE(sample_time_condition(law, at_one * T(1.01)).violated());
}

TYPED_TEST(EveryLaw, FiniteClosedFormMatchesAnRk4Integration) {
  // Every law whose closed form is finite, from both sides and three distances (double only:
  // the integration is in double).
  if constexpr (std::is_same_v<typename TypeParam::Scalar, double>) {
    const auto law = make_law<TypeParam>();
    for (double s0 : {6.0, -2.5, 0.3})
      if (law.reaching_time(s0).kind == ReachKind::kFinite)
        adrcsm_test::expect_closed_form_matches_rk4(law, s0, 2e-5);
  }
}

TEST(EulerCycleNote, CrlsBandLiesBetweenItsLowAndHighWhereverSArrives) {
  // The note's claim, checked on the map it describes: from s0 all over one step eps T, the
  // Euler map's band is between eps T / 2 and eps T, and both ends are approached.
  const Crl<double> crl({.epsilon = 100.0});
  const double dt = 1e-3;
  const EulerCycleNote<double> note = euler_cycle_note(crl, dt, 0.0);
  ASSERT_NE(note.text, nullptr);
  EXPECT_EQ(note.low, 0.05);
  EXPECT_EQ(note.high, 0.1);
  double least = 1.0, most = 0.0;
  for (int i = 1; i < 200; ++i) {
    const double s0 = 1.0 + 0.1 * i / 200.0;  // one step's worth of arrival phases
    const double band = analyse_band(crl, dt, 0.0, s0).band;
    EXPECT_GE(band, note.low * (1 - 1e-12)) << s0;
    EXPECT_LE(band, note.high * (1 + 1e-12)) << s0;
    least = std::min(least, band);
    most = std::max(most, band);
  }
  EXPECT_LT(least, 0.052);
  EXPECT_GT(most, 0.098);
  // Disturbed, the cycle is another one: no note; and a law without a note has none.
  EXPECT_EQ(euler_cycle_note(crl, dt, 1.0).text, nullptr);
  EXPECT_EQ(euler_cycle_note(Brl<double>(), dt, 0.0).text, nullptr);
}

// --- Closed-form reaching times against an RK4 integration of s' = law(s) ---------------

TEST(ReachingTime, CrlPrlErlClosedFormsMatchIntegration) {
  for (double s0 : {6.0, -2.5, 0.3}) {
    adrcsm_test::expect_closed_form_matches_rk4(Crl<double>({.epsilon = 5.0}), s0, 1e-5);
    adrcsm_test::expect_closed_form_matches_rk4(Prl<double>({.epsilon = 5.0, .alpha = 0.5}), s0,
                                                1e-5);
    adrcsm_test::expect_closed_form_matches_rk4(Prl<double>({.epsilon = 2.0, .alpha = 0.3}), s0,
                                                1e-5);
    adrcsm_test::expect_closed_form_matches_rk4(
        Erl<double>({.epsilon = 5.0, .alpha = 0.5, .beta = 2.0, .p = 1.0}), s0, 1e-5);
    adrcsm_test::expect_closed_form_matches_rk4(
        Erl<double>({.epsilon = 3.0, .alpha = 0.2, .beta = 0.7, .p = 1.0}), s0, 1e-5);
  }
}

TEST(ReachingTime, AsymptoticLawsSayThereIsNoFiniteTime) {
  const auto sprl = Sprl<double>{}.reaching_time(6.0);
  const auto dhrl = Dhrl<double>{}.reaching_time(-6.0);
  EXPECT_EQ(sprl.kind, ReachKind::kAsymptotic);
  EXPECT_TRUE(std::isinf(sprl.seconds));
  EXPECT_EQ(dhrl.kind, ReachKind::kAsymptotic);
  // SPRL is linear inside the band: from s0 = delta, s = delta exp(-eps t / delta^(1-alpha))
  // never crosses zero within any horizon.
  const Sprl<double> law({.epsilon = 5.0, .alpha = 0.5, .delta = 0.5});
  EXPECT_TRUE(std::isinf(
      adrcsm_test::rk4_crossing_time([&](double s) { return law(s); }, 0.5, 1e-3, 50.0)));
}

TEST(ReachingTime, ErlWithoutUnitPowerHasNoClosedForm) {
  const auto rt =
      Erl<double>({.epsilon = 5.0, .alpha = 0.5, .beta = 2.0, .p = 2.0}).reaching_time(1.0);
  EXPECT_EQ(rt.kind, ReachKind::kNoClosedForm);
  EXPECT_TRUE(std::isnan(rt.seconds));
}

// --- fal and the DHRL readings ---------------------------------------------------------------

TEST(Fal, IsContinuousAtDeltaAndLinearInside) {
  const double alpha = 0.5, delta = 0.5;
  EXPECT_NEAR(fal(delta + 1e-12, alpha, delta), fal(delta, alpha, delta), 1e-11);
  EXPECT_DOUBLE_EQ(fal(delta, alpha, delta), std::pow(delta, alpha));
  EXPECT_DOUBLE_EQ(fal(0.1, alpha, delta), 0.1 / std::pow(delta, 1 - alpha));
  EXPECT_DOUBLE_EQ(fal(-0.2, alpha, delta), -0.2 / std::pow(delta, 1 - alpha));
  EXPECT_DOUBLE_EQ(fal(4.0, alpha, delta), 2.0);
}

TEST(Dhrl, LiteralVariantUsesSCosh) {
  const Dhrl<double> sinh_form({.k1 = 2, .k2 = 3, .a = 0.5, .b = 0.25});
  const Dhrl<double> s_cosh({.k1 = 2, .k2 = 3, .a = 0.5, .b = 0.25, .form = DhrlForm::kSCosh});
  const double s = 1.7;
  EXPECT_DOUBLE_EQ(sinh_form(s), -2 * std::tanh(0.5 * s) - 3 * std::sinh(0.25 * s));
  EXPECT_DOUBLE_EQ(s_cosh(s), -2 * std::tanh(0.5 * s) - 3 * s * std::cosh(0.25 * s));
}

}  // namespace
}  // namespace adrcsm

namespace adrcsm {
namespace {

TEST(Fal, UsesOneMinusAlphaInsideTheBand) {
  const double alpha = 0.3, delta = 0.5;
  EXPECT_DOUBLE_EQ(fal(0.1, alpha, delta), 0.1 / std::pow(delta, 1 - alpha));
  EXPECT_NEAR(fal(delta - 1e-12, alpha, delta), fal(delta + 1e-12, alpha, delta), 1e-11);
}

TEST(Erl, DenominatorUsesThePowerP) {
  const Erl<double> law({.epsilon = 5.0, .alpha = 0.5, .beta = 2.0, .p = 2.0});
  EXPECT_DOUBLE_EQ(law.denominator(0.7), 0.5 + 0.5 * std::exp(-2.0 * std::pow(0.7, 2.0)));
  // Finite time without a closed form: int_0^s0 D(s) ds / eps, by quadrature, against RK4.
  const double s0 = 2.0;
  const double quad =
      adrcsm_test::romberg([&](double s) { return law.denominator(s); }, 0.0, s0) / 5.0;
  const double rk4 =
      adrcsm_test::rk4_crossing_time([&](double s) { return law(s); }, s0, 1e-5, 10.0);
  EXPECT_NEAR(rk4, quad, 1e-6);
  EXPECT_EQ(law.reaching_time(0.0).kind, ReachKind::kFinite);
}

}  // namespace
}  // namespace adrcsm

namespace adrcsm {
namespace {

TEST(AllLaws, OffersThePapersLawsAndGaosUnderTheirKeys) {
  // The laws the paper compares (section 2) and the sampled baseline, each under the key
  // scenario files use; a new law adds to the list, none of these leaves it.
  for (const char* key : {"crl", "prl", "erl", "sprl", "dhrl", "brl", "gao"}) {
    std::string owner;
    EXPECT_TRUE(with_key(key, AllLaws<double>{}, [&]<class L>(std::type_identity<L>) {
      owner = L::kName;
    })) << key;
    EXPECT_EQ(owner, key == std::string("gao") ? std::string("Gao") : [&] {
      std::string up = key;
      for (char& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      return up;
    }()) << key;
  }
  EXPECT_FALSE(with_key("blr", AllLaws<double>{}, [](auto) {}));
}

}  // namespace
}  // namespace adrcsm
