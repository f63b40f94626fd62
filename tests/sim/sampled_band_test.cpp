// The band analysis of adrcsm/band.hpp against the simulated sampled-data closed loop.
//
// Plant (section 3's nominal form): x1' = x2, x2' = h + u with a constant h, so that
// e3 = -h; with no observer (e3_hat = 0) and b0 = b = 1 the loop's error system is the double
// integrator, and s and e2 follow the zoh map of adrcsm/sampled.hpp exactly (d = e3 - e3_hat
// = -h). The band seen in the trace after the transient must agree with the zoh map's to 1 %
// (the trace sees the orbit at its samples, as the map does), and with the Euler map's, which
// leaves out the change of c1 e2 within a sample (a relative O(c1 T) effect; c1 = 1 here), to
// 10 %.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "adrcsm/adrcsm.hpp"
#include "sim/any_controller.hpp"
#include "sim/paper_plants.hpp"
#include "sim/reference.hpp"
#include "sim/simulate.hpp"

namespace adrcsm::sim {
namespace {

struct Case {
  std::string name;
  LawConfig law;
  bool safe;
  double h;  ///< the plant's constant: d = -h
};

std::vector<Case> cases() {
  const LawConfig crl = CrlParams<double>{.epsilon = 100};
  const LawConfig prl = PrlParams<double>{.epsilon = 100, .alpha = 0.5};
  const LawConfig erl = ErlParams<double>{.epsilon = 100, .alpha = 0.5, .beta = 2, .p = 1};
  const LawConfig sprl = SprlParams<double>{.epsilon = 100, .alpha = 0.5, .delta = 0.5};
  const LawConfig dhrl = DhrlParams<double>{.k1 = 100, .k2 = 10, .a = 1, .b = 0.1};
  const LawConfig brl = BrlParams<double>{.epsilon = 100, .a = 0.5};
  const LawConfig gao = GaoParams<double>{.epsilon = 100, .q = 10};
  std::vector<Case> out;
  // Nominal (d = 0): the laws whose sampled map has an attracting cycle (CRL's 2-cycle depends
  // on the phase at which s arrives, so it is checked under a load, where it does not).
  for (const auto& [name, law] : {std::pair{"PRL", prl}, {"BRL", brl}, {"Gao", gao}})
    out.push_back({std::string(name) + ", d = 0", law, false, 0.0});
  // A constant load, every law as published and sampled-safe. h = 10 sqrt(3): with it the
  // steps eps T + h T and eps T - h T of CRL's (and nearly Gao's) orbit have an irrational
  // ratio, so the orbit fills its band whatever the phase s arrives at (at h = 20 the orbit
  // is periodic and its band depends on that phase, which the within-sample drift shifts).
  const double h = 10.0 * std::sqrt(3.0);
  for (const auto& [name, law] : {std::pair{"CRL", crl},
                                  {"PRL", prl},
                                  {"ERL", erl},
                                  {"SPRL", sprl},
                                  {"DHRL", dhrl},
                                  {"BRL", brl},
                                  {"Gao", gao}})
    for (const bool safe : {false, true})
      out.push_back(
          {std::string(name) + (safe ? "-safe" : "") + ", d = -10 sqrt(3)", law, safe, h});
  return out;
}

class SampledBandAgainstTheLoop : public ::testing::TestWithParam<double> {};

TEST_P(SampledBandAgainstTheLoop, TheBandSeenAfterTheTransientIsTheComputedOne) {
  const double T = GetParam();
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name + ", T = " + std::to_string(T));
    ExpressionPlant plant({.g = "0", .h = "h", .g_dot = "", .parameters = {{"h", c.h}}}, 1.0,
                          {0.2, 0.0});
    StepReference ref(0.0, 0.0);
    auto ctl = make_controller({.c1 = 1.0}, c.law, NoObserverParams{}, {.safe = c.safe});
    SimConfig cfg;
    cfg.duration = 1.0;
    cfg.sample_time = T;
    cfg.record_e3 = false;
    double s0 = std::nan(""), e20 = 0.0, seen = 0.0;
    const SimStatus st = simulate(plant, ref, {ctl.get()}, cfg, [&](int, const TraceRow& r) {
      if (std::isnan(s0)) {
        s0 = r.s;
        e20 = r.e2;
      }
      if (r.t >= 0.8) seen = std::max(seen, std::abs(r.s));
    });
    ASSERT_TRUE(st.ok()) << st.message;
    const SampledParams<double> form{.safe = c.safe};
    for (const double c1 : {1.0, 0.0}) {
      const auto computed =
          sampled_band(c.law, form, {T, c1, e20}, -c.h, s0, {.max_samples = 1000000});
      ASSERT_TRUE(std::isfinite(computed.band)) << settling_key(computed.settling);
      ASSERT_GT(computed.band, 0.0);
      EXPECT_NEAR(seen, computed.band, (c1 > 0 ? 0.01 : 0.1) * computed.band)
          << (c1 > 0 ? "zoh: " : "euler: ") << settling_key(computed.settling) << " ("
          << band_method_key(computed.method) << ")";
    }
  }
}

// On the double integrator x1'' = u with xd = 0 (e3 = 0, no observer needed) the zoh map is the
// loop itself (RK4 integrates a held u exactly), so every sampled form must keep s on its side
// of the surface in the simulated loop as it does in the model: no sample changes the sign of
// s (both sides beyond 1e-12 |s0|, so that rounding at the surface does not count), every law,
// at 10 kHz, 1 kHz and 100 Hz. The published BRL, for contrast, crosses at every sample.
TEST(SampledFormsInTheLoop, NeverCarrySAcrossTheSurfaceOfTheDoubleIntegrator) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<std::string, SampledParams<double>>> forms{
      {"deadbeat cap", {.safe = true}},
      {"kappa 150", {.safe = true, .kappa = 150, .layer = inf}},
      {"kappa 150, layer 1e-3", {.safe = true, .kappa = 150, .layer = 1e-3}},
      {"implicit", {.discretization = LawDiscretization::kImplicit}}};
  auto crossings = [](const LawConfig& law, const SampledParams<double>& form, double T) {
    ExpressionPlant plant({.g = "0", .h = "0", .g_dot = "", .parameters = {}}, 1.0, {0.2, 0.0});
    StepReference ref(0.0, 0.0);
    auto ctl = make_controller({.c1 = 30.0}, law, NoObserverParams{}, form);
    SimConfig cfg;
    cfg.duration = 1.0;
    cfg.sample_time = T;
    cfg.record_e3 = false;
    std::vector<double> s;
    const SimStatus st =
        simulate(plant, ref, {ctl.get()}, cfg, [&](int, const TraceRow& r) { s.push_back(r.s); });
    EXPECT_TRUE(st.ok()) << st.message;
    const double tol = 1e-12 * std::abs(s.front());
    int n = 0;
    for (std::size_t k = 1; k < s.size(); ++k)
      if (std::abs(s[k - 1]) > tol && std::abs(s[k]) > tol && (s[k - 1] > 0) != (s[k] > 0)) ++n;
    return n;
  };
  const std::vector<std::pair<std::string, LawConfig>> laws{
      {"CRL", CrlParams<double>{.epsilon = 100}},
      {"PRL", PrlParams<double>{.epsilon = 100, .alpha = 0.5}},
      {"ERL", ErlParams<double>{.epsilon = 100, .alpha = 0.5, .beta = 2, .p = 1}},
      {"SPRL", SprlParams<double>{.epsilon = 100, .alpha = 0.5, .delta = 0.5}},
      {"DHRL", DhrlParams<double>{.k1 = 100, .k2 = 10, .a = 1, .b = 0.1}},
      {"BRL", BrlParams<double>{.epsilon = 100, .a = 0.5}},
      {"Gao", GaoParams<double>{.epsilon = 100, .q = 10}}};
  for (const double T : {1e-4, 1e-3, 1e-2})
    for (const auto& [law_name, law] : laws)
      for (const auto& [form_name, form] : forms)
        EXPECT_EQ(crossings(law, form, T), 0) << law_name << ", " << form_name << ", T = " << T;
  EXPECT_GT(crossings(laws[5].second, {}, 1e-3), 900) << "the published BRL";
}

INSTANTIATE_TEST_SUITE_P(OneAndTenKilohertz, SampledBandAgainstTheLoop,
                         ::testing::Values(1e-3, 1e-4));

}  // namespace
}  // namespace adrcsm::sim
