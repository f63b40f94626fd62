// Every parameter's bad values get a message naming the object, the field, the value and
// the allowed range, through validate() and through the throwing constructor.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "adrcsm/adrcsm.hpp"

namespace adrcsm {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string value_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Sets one field of a parameter struct to a bad value, then checks both paths.
template <class Params, class Make>
void expect_rejected(const char* owner, const char* field, double Params::*member, double bad,
                     const char* allowed, Make make) {
  Params p{};
  p.*member = bad;
  const std::string expected = std::string(owner) + ": " + field + " = " + value_text(bad) +
                               " is outside the allowed range " + allowed;
  const ParamError e = p.validate();
  ASSERT_TRUE(e) << owner << "." << field << " = " << bad;
  EXPECT_STREQ(e.name, field);
  EXPECT_EQ(to_string(e), expected);
  try {
    make(p);
    ADD_FAILURE() << "no exception for " << expected;
  } catch (const std::invalid_argument& ex) {
    EXPECT_EQ(std::string(ex.what()), expected);
  }
}

template <class Params, class Make>
void positive_field(const char* owner, const char* field, double Params::*member, Make make) {
  for (double bad : {0.0, -1.0, kNan, kInf, -kInf})
    expect_rejected<Params>(owner, field, member, bad, "(0, inf)", make);
}
template <class Params, class Make>
void unit_field(const char* owner, const char* field, double Params::*member, Make make) {
  for (double bad : {0.0, 1.0, 1.5, -0.2, kNan, kInf})
    expect_rejected<Params>(owner, field, member, bad, "(0, 1)", make);
}

TEST(Params, ReachingLawsRejectEveryBadValueWithItsName) {
  auto crl = [](auto p) { Crl<double>{p}; };
  auto prl = [](auto p) { Prl<double>{p}; };
  auto erl = [](auto p) { Erl<double>{p}; };
  auto sprl = [](auto p) { Sprl<double>{p}; };
  auto dhrl = [](auto p) { Dhrl<double>{p}; };
  auto brl = [](auto p) { Brl<double>{p}; };
  positive_field<CrlParams<double>>("CRL", "epsilon", &CrlParams<double>::epsilon, crl);
  positive_field<PrlParams<double>>("PRL", "epsilon", &PrlParams<double>::epsilon, prl);
  unit_field<PrlParams<double>>("PRL", "alpha", &PrlParams<double>::alpha, prl);
  positive_field<ErlParams<double>>("ERL", "epsilon", &ErlParams<double>::epsilon, erl);
  unit_field<ErlParams<double>>("ERL", "alpha", &ErlParams<double>::alpha, erl);
  positive_field<ErlParams<double>>("ERL", "beta", &ErlParams<double>::beta, erl);
  positive_field<ErlParams<double>>("ERL", "p", &ErlParams<double>::p, erl);
  positive_field<SprlParams<double>>("SPRL", "epsilon", &SprlParams<double>::epsilon, sprl);
  unit_field<SprlParams<double>>("SPRL", "alpha", &SprlParams<double>::alpha, sprl);
  positive_field<SprlParams<double>>("SPRL", "delta", &SprlParams<double>::delta, sprl);
  positive_field<DhrlParams<double>>("DHRL", "k1", &DhrlParams<double>::k1, dhrl);
  positive_field<DhrlParams<double>>("DHRL", "k2", &DhrlParams<double>::k2, dhrl);
  positive_field<DhrlParams<double>>("DHRL", "a", &DhrlParams<double>::a, dhrl);
  positive_field<DhrlParams<double>>("DHRL", "b", &DhrlParams<double>::b, dhrl);
  positive_field<BrlParams<double>>("BRL", "epsilon", &BrlParams<double>::epsilon, brl);
  positive_field<BrlParams<double>>("BRL", "a", &BrlParams<double>::a, brl);
}

TEST(Params, ObserversRejectEveryBadValueWithItsName) {
  auto reso = [](auto p) { Reso<double>{p}; };
  positive_field<ResoParams<double>>("RESO", "omega0", &ResoParams<double>::omega0, reso);
  for (double bad : {kNan, kInf})
    expect_rejected<ResoParams<double>>("RESO", "e3_hat0", &ResoParams<double>::e3_hat0, bad,
                                        "(-inf, inf), finite", reso);
  positive_field<UsdeParams<double>>("USDE", "k", &UsdeParams<double>::k,
                                     [](auto p) { Usde<double>{p}; });
  positive_field<LesoParams<double>>("LESO", "omega0", &LesoParams<double>::omega0,
                                     [](auto p) { Leso<double>{p}; });
}

TEST(Params, ControllerRejectsEveryBadValueWithItsName) {
  auto make = [](auto p) { SlidingModeController(p, Crl<double>{}, NoObserver<double>{}); };
  using P = ControllerParams<double>;
  positive_field<P>("controller", "c1", &P::c1, make);
  for (double bad : {0.0, kNan, kInf, -kInf})
    expect_rejected<P>("controller", "b0", &P::b0, bad, "finite and nonzero", make);
  for (double bad : {0.0, -3.0, kNan, -kInf})
    expect_rejected<P>("controller", "u_max", &P::u_max, bad, "(0, inf]", make);
  EXPECT_FALSE(P{.u_max = kInf}.validate());
  EXPECT_FALSE(P{.b0 = -2.0}.validate());
}

TEST(Params, DefaultsAreValid) {
  EXPECT_FALSE(CrlParams<double>{}.validate());
  EXPECT_FALSE(PrlParams<double>{}.validate());
  EXPECT_FALSE(ErlParams<double>{}.validate());
  EXPECT_FALSE(SprlParams<double>{}.validate());
  EXPECT_FALSE(DhrlParams<double>{}.validate());
  EXPECT_FALSE(BrlParams<double>{}.validate());
  EXPECT_FALSE(ResoParams<double>{}.validate());
  EXPECT_FALSE(UsdeParams<double>{}.validate());
  EXPECT_FALSE(LesoParams<double>{}.validate());
  EXPECT_FALSE(ControllerParams<double>{}.validate());
  EXPECT_EQ(to_string(ParamError{}), "no error");
}

}  // namespace
}  // namespace adrcsm

namespace adrcsm {
namespace {

TEST(Params, ReportsTheFirstBadFieldInDeclarationOrder) {
  const ParamError e = BrlParams<double>{.epsilon = -1.0, .a = -2.0}.validate();
  EXPECT_STREQ(e.name, "epsilon");
  const ParamError c = ControllerParams<double>{.c1 = 0.0, .b0 = 0.0}.validate();
  EXPECT_STREQ(c.name, "c1");
}

}  // namespace
}  // namespace adrcsm
