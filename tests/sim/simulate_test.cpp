// The closed loop against computations written here from the documented equations: a
// hand-written sampled loop with the core controller, the RK4 order of the substeps, the
// continuous mode as an ODE and as the T -> 0 limit of the sampled one, divergence, the
// lumped disturbance of the unmatched plant and the output-only LESO.
#include "sim/simulate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "adrcsm/adrcsm.hpp"
#include "sim/joint_pair.hpp"
#include "sim/loop.hpp"
#include "sim/paper_plants.hpp"
#include "sim/reference.hpp"

namespace adrcsm::sim {
namespace {

// The loop's requirements, stated as concepts: every controller and plant the simulator runs
// meets them, and a type without the sampled update or the plant's step does not.
struct NoSampledUpdate {
  const ControllerParams<double>& params() const;
  bool needs_rate() const;
  bool reads_model_e3() const;
};
static_assert(detail::LoopController<AnyController>);
static_assert(!detail::LoopController<NoSampledUpdate>);
static_assert(detail::LoopControllers<std::vector<AnyController*>>);
static_assert(detail::LoopControllers<detail::OneController<AnyController>>);
static_assert(!detail::LoopControllers<std::vector<NoSampledUpdate*>>);
static_assert(detail::LoopPlant<Plant> && detail::LoopPlant<PaperPlant> &&
              detail::LoopPlant<ExpressionPlant> && detail::LoopPlant<JointPair>);
static_assert(!detail::LoopPlant<NoSampledUpdate>);

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// --- The paper's unmatched plant (eq. 59), written here again -------------------------------
//   x1' = x2 + sin(x1),  x2' = 10 sin(0.5 x1) + cos(x2) + b u,
//   g' = cos(x1) (x2 + sin(x1)),  e3 = -(g' + h).
struct Unmatched {
  double b = 1.0;
  std::array<double, 2> f(const std::array<double, 2>& x, double u) const {
    return {x[1] + std::sin(x[0]), 10.0 * std::sin(0.5 * x[0]) + std::cos(x[1]) + b * u};
  }
  static double rate(const std::array<double, 2>& x) { return x[1] + std::sin(x[0]); }
  static double e3(const std::array<double, 2>& x) {
    const double g_dot = std::cos(x[0]) * (x[1] + std::sin(x[0]));
    const double h = 10.0 * std::sin(0.5 * x[0]) + std::cos(x[1]);
    return -(g_dot + h);
  }
};

// The matched plant (eq. 58): x1' = x2, x2' = 10 sin(0.5 x1) + cos(x2) + b u.
struct Matched {
  double b = 1.0;
  std::array<double, 2> f(const std::array<double, 2>& x, double u) const {
    return {x[1], 10.0 * std::sin(0.5 * x[0]) + std::cos(x[1]) + b * u};
  }
};

// One classic RK4 step of x' = f(t, x) from time t with step h.
template <std::size_t N, class F>
std::array<double, N> rk4_step(const F& f, double t, std::array<double, N> x, double h) {
  auto add = [](std::array<double, N> a, const std::array<double, N>& d, double c) {
    for (std::size_t i = 0; i < N; ++i) a[i] += c * d[i];
    return a;
  };
  const auto k1 = f(t, x);
  const auto k2 = f(t + 0.5 * h, add(x, k1, 0.5 * h));
  const auto k3 = f(t + 0.5 * h, add(x, k2, 0.5 * h));
  const auto k4 = f(t + h, add(x, k3, h));
  for (std::size_t i = 0; i < N; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return x;
}

// Classic RK4 with u held.
template <class Plant>
std::array<double, 2> rk4(const Plant& p, std::array<double, 2> x, double u, double h) {
  return rk4_step([&](double, const std::array<double, 2>& y) { return p.f(y, u); }, 0.0, x, h);
}

// xd = A sin(w t) with its derivatives, written here.
Reference<double> sine(double t, double A = 1.0, double w = 1.0) {
  return {A * std::sin(w * t), A * w * std::cos(w * t), -A * w * w * std::sin(w * t)};
}

std::vector<TraceRow> collect(Plant& plant, const ReferenceSignal& ref, AnyController& ctl,
                              const SimConfig& cfg, SimStatus* status = nullptr) {
  std::vector<TraceRow> rows;
  const SimStatus st = simulate(plant, ref, {&ctl}, cfg, [&](int channel, const TraceRow& r) {
    EXPECT_EQ(channel, 0);
    rows.push_back(r);
  });
  if (status) *status = st;
  return rows;
}

// A run of `duration` s sampled every `sample_time` s, the other settings at their defaults.
SimConfig run_config(double duration, double sample_time) {
  SimConfig cfg;
  cfg.duration = duration;
  cfg.sample_time = sample_time;
  return cfg;
}

void expect_rows_near(const TraceRow& a, const TraceRow& b, double tol, long k) {
  for (const auto& [name, member] : adrcsm::sim::kTraceColumns) {
    const double x = a.*member, y = b.*member;
    if (std::isnan(x) && std::isnan(y)) continue;
    EXPECT_LE(std::abs(x - y), tol * (1.0 + std::abs(y))) << name << " at row " << k;
  }
}

// --- (a) The sampled loop = the six documented steps --------------------------------------

// The documented loop, written with the core controller: sample, update (command and
// observer step), row, RK4 substeps with u held.
template <class Law, class Obs>
std::vector<TraceRow> hand_loop(SlidingModeController<Law, Obs> ctl, const Unmatched& plant,
                                std::array<double, 2> x, double T, long n, int substeps) {
  std::vector<TraceRow> rows;
  const double c1 = ctl.params().c1;
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * T;
    const Reference<double> r = sine(t);
    const double y_dot = Unmatched::rate(x);
    const double e3 = Unmatched::e3(x);
    const double u = ctl.update(r, {x[0], Obs::kEstimatesRate ? kNan : y_dot, e3}, T);
    EXPECT_EQ(ctl.faults(), 0u);
    const double e1 = r.xd - x[0], e2 = r.xd_dot - y_dot;
    rows.push_back(
        {t, x[0], x[1], r.xd, e1, e2, c1 * e1 + e2, u, ctl.state().e3_hat, e3, x[0], y_dot, u});
    for (int j = 0; j < substeps; ++j) x = rk4(plant, x, u, T / substeps);
  }
  return rows;
}

template <class LawP, class ObsP, class Law, class Obs>
void compare_with_hand_loop(const ControllerParams<double>& p, const LawP& lp, const ObsP& op,
                            const Law& law, const Obs& obs, double b, std::array<double, 2> x0,
                            int substeps) {
  const double T = 1e-3;
  SimConfig cfg = run_config(2.0, T);
  cfg.substeps = substeps;
  PaperPlant plant(PaperPlantKind::kUnmatched, b, x0);
  SineReference ref(1.0, 1.0, 0.0, 0.0);
  auto ctl = make_controller(p, lp, op);
  SimStatus st;
  const auto rows = collect(plant, ref, *ctl, cfg, &st);
  ASSERT_TRUE(st.ok()) << st.message;
  const long n = 2000;
  ASSERT_EQ(static_cast<long>(rows.size()), n);
  EXPECT_EQ(st.samples, n);
  const auto expected =
      hand_loop(SlidingModeController<Law, Obs>(p, law, obs), Unmatched{b}, x0, T, n, substeps);
  for (long k = 0; k < n; ++k) expect_rows_near(rows[k], expected[k], 1e-12, k);
}

TEST(SimulateSampled, BrlWithResoMatchesTheDocumentedLoop) {
  const ControllerParams<double> p{.c1 = 10, .b0 = 1.0};
  const BrlParams<double> lp{.epsilon = 30, .a = 0.5};
  const ResoParams<double> op{.omega0 = 10};
  compare_with_hand_loop(p, LawConfig(lp), ObserverConfig(op), Brl<double>(lp), Reso<double>(op),
                         1.0, {0.0, 0.0}, 1);
}

TEST(SimulateSampled, SaturatedCrlWithUsdeAndMismatchedGainMatchesTheDocumentedLoop) {
  const ControllerParams<double> p{.c1 = 10, .b0 = 1.0, .u_max = 8.0};
  const CrlParams<double> lp{.epsilon = 20};
  const UsdeParams<double> op{.k = 0.1, .method = Discretization::kZeroOrderHold};
  compare_with_hand_loop(p, LawConfig(lp), ObserverConfig(op), Crl<double>(lp), Usde<double>(op),
                         1.3, {0.3, -0.2}, 3);
}

TEST(SimulateSampled, SprlWithLesoMatchesTheDocumentedLoop) {
  const ControllerParams<double> p{.c1 = 10, .b0 = 1.0};
  const SprlParams<double> lp{.epsilon = 30, .alpha = 0.5, .delta = 0.5};
  const LesoParams<double> op{.omega0 = 40};
  compare_with_hand_loop(p, LawConfig(lp), ObserverConfig(op), Sprl<double>(lp), Leso<double>(op),
                         1.0, {0.2, 0.0}, 2);
}

TEST(SimulateSampled, ModelObserverMatchesTheDocumentedLoop) {
  const ControllerParams<double> p{.c1 = 10, .b0 = 1.0};
  const PrlParams<double> lp{.epsilon = 30, .alpha = 0.5};
  compare_with_hand_loop(p, LawConfig(lp), ObserverConfig(ModelObserverParams{}), Prl<double>(lp),
                         ModelObserver<double>{}, 1.0, {0.0, 0.5}, 1);
}

// A plant that forwards to a PaperPlant through the Plant interface only: ref() is Plant's,
// so the simulator runs its generic loop (run-time sizes, std::vector state, virtual calls)
// where the PaperPlant itself gets the loop compiled for it (std::array state, inlined).
class Forwarding final : public Plant {
 public:
  explicit Forwarding(PaperPlant& p) : p_(p) {}
  int channels() const override { return p_.channels(); }
  std::string channel_name(int c) const override { return p_.channel_name(c); }
  std::size_t state_size() const override { return p_.state_size(); }
  std::vector<double> initial_state() const override { return p_.initial_state(); }
  void derivative(double t, std::span<const double> x, std::span<const double> u,
                  std::span<double> dx) const override {
    p_.derivative(t, x, u, dx);
  }
  ChannelSample sample(int c, double t, std::span<const double> x,
                       std::span<const double> u_prev) override {
    p_.want_disturbance(disturbance_wanted());
    return p_.sample(c, t, x, u_prev);
  }
  double nominal_b(int c) const override { return p_.nominal_b(c); }
  void step(double t, double h, std::span<double> x, std::span<const double> u) const override {
    p_.step(t, h, x, u);
  }

 private:
  PaperPlant& p_;
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(SimulateSampled, TheLoopCompiledForThePlantAndTheGenericLoopAgreeBitForBit) {
  struct Case {
    LawConfig law;
    ObserverConfig observer;
    int substeps;
    bool record_e3;
  };
  const std::vector<Case> cases{
      {BrlParams<double>{.epsilon = 30, .a = 0.5}, ResoParams<double>{.omega0 = 10}, 1, false},
      {SprlParams<double>{.epsilon = 30, .alpha = 0.5, .delta = 0.5},
       LesoParams<double>{.omega0 = 40}, 3, true},
      {CrlParams<double>{.epsilon = 20}, UsdeParams<double>{.k = 0.1}, 2, true},
      {PrlParams<double>{.epsilon = 30, .alpha = 0.5}, ModelObserverParams{}, 1, true}};
  for (const Case& c : cases) {
    SimConfig cfg = run_config(1.5, 1e-3);
    cfg.substeps = c.substeps;
    cfg.record_e3 = c.record_e3;
    PaperPlant direct(PaperPlantKind::kUnmatched, 1.2, {0.2, -0.1});
    PaperPlant inner(PaperPlantKind::kUnmatched, 1.2, {0.2, -0.1});
    Forwarding generic(inner);
    ASSERT_TRUE(std::holds_alternative<PaperPlant*>(direct.ref()));
    ASSERT_TRUE(std::holds_alternative<Plant*>(generic.ref()));
    const SineReference ref(1.0, 1.0, 0.0, 0.0);
    const ControllerParams<double> p{.c1 = 10, .b0 = 1.0, .u_max = 40.0};
    auto ctl_a = make_controller(p, c.law, c.observer);
    auto ctl_b = make_controller(p, c.law, c.observer);
    SimStatus st_a, st_b;
    const auto a = collect(direct, ref, *ctl_a, cfg, &st_a);
    const auto b = collect(generic, ref, *ctl_b, cfg, &st_b);
    ASSERT_TRUE(st_a.ok()) << st_a.message;
    ASSERT_TRUE(st_b.ok()) << st_b.message;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      const double fa[] = {a[k].t, a[k].x1, a[k].x2, a[k].e1, a[k].u, a[k].e3_hat, a[k].e3};
      const double fb[] = {b[k].t, b[k].x1, b[k].x2, b[k].e1, b[k].u, b[k].e3_hat, b[k].e3};
      for (std::size_t i = 0; i < std::size(fa); ++i)
        ASSERT_TRUE(same_bits(fa[i], fb[i]))
            << "row " << k << " column " << i << ": " << fa[i] << " vs " << fb[i] << " (substeps "
            << c.substeps << ")";
    }
  }
}

TEST(SimulateSampled, RowCountIsRoundedDurationOverSampleTime) {
  for (const auto& [duration, T, n] : std::vector<std::tuple<double, double, long>>{
           {1.0, 1e-3, 1000}, {0.3, 0.1, 3}, {1.04, 0.1, 10}, {1.06, 0.1, 11}}) {
    const SimConfig cfg = run_config(duration, T);
    EXPECT_EQ(sample_count(cfg), n);
    PaperPlant plant(PaperPlantKind::kNominal, 1.0, {0.0, 0.0});
    StepReference ref(1.0, 0.0);
    auto ctl = make_controller({.c1 = 5}, CrlParams<double>{.epsilon = 5}, NoObserverParams{});
    SimStatus st;
    const auto rows = collect(plant, ref, *ctl, cfg, &st);
    EXPECT_TRUE(st.ok());
    ASSERT_EQ(static_cast<long>(rows.size()), n);
    for (long k = 0; k < n; ++k) EXPECT_DOUBLE_EQ(rows[k].t, static_cast<double>(k) * T);
    EXPECT_DOUBLE_EQ(st.stop_time, static_cast<double>(n - 1) * T);
  }
}

TEST(SimulateSampled, ProgressIsReportedUpToTheWholeRun) {
  const SimConfig cfg = run_config(1.0, 1e-3);
  PaperPlant plant(PaperPlantKind::kNominal, 1.0, {0.0, 0.0});
  StepReference ref(1.0, 0.0);
  auto ctl = make_controller({.c1 = 5}, CrlParams<double>{.epsilon = 5}, NoObserverParams{});
  std::vector<double> fractions;
  simulate(
      plant, ref, {ctl.get()}, cfg, [](int, const TraceRow&) {},
      [&](double f) { fractions.push_back(f); });
  ASSERT_FALSE(fractions.empty());
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
  EXPECT_GT(fractions.front(), 0.0);
}

// --- (b) Substeps: the plant integration error falls like h^4 --------------------------------

std::vector<TraceRow> matched_dhrl_run(int substeps, double T, Mode mode = Mode::kSampled,
                                       double duration = 2.0) {
  SimConfig cfg = run_config(duration, T);
  cfg.substeps = substeps;
  cfg.mode = mode;
  PaperPlant plant(PaperPlantKind::kMatched, 1.0, {0.0, 0.0});
  SineReference ref(1.0, 2.0, 0.0, 0.0);
  // DHRL is smooth everywhere, so the closed loop is a smooth ODE between samples.
  auto ctl = make_controller({.c1 = 3}, DhrlParams<double>{.k1 = 5, .k2 = 0.5, .a = 1, .b = 0.5},
                             NoObserverParams{});
  SimStatus st;
  auto rows = collect(plant, ref, *ctl, cfg, &st);
  EXPECT_TRUE(st.ok()) << st.message;
  return rows;
}

double max_x1_difference(const std::vector<TraceRow>& a, const std::vector<TraceRow>& b,
                         std::size_t stride_a = 1, std::size_t stride_b = 1) {
  double d = 0.0;
  for (std::size_t i = 0, j = 0; i < a.size() && j < b.size(); i += stride_a, j += stride_b) {
    EXPECT_NEAR(a[i].t, b[j].t, 1e-9);
    d = std::max(d, std::abs(a[i].x1 - b[j].x1));
  }
  return d;
}

TEST(SimulateSubsteps, ErrorShrinksWithFourthOrder) {
  const double T = 0.02;
  const auto reference = matched_dhrl_run(256, T);
  std::vector<double> err;
  for (const int m : {1, 2, 4, 8})
    err.push_back(max_x1_difference(matched_dhrl_run(m, T), reference));
  for (std::size_t i = 0; i + 1 < err.size(); ++i) {
    const double order = std::log2(err[i] / err[i + 1]);
    EXPECT_GT(order, 3.5) << "substeps " << (1 << i) << " -> " << (2 << i) << ": errors " << err[i]
                          << ", " << err[i + 1];
    EXPECT_LT(order, 4.5) << "substeps " << (1 << i) << " -> " << (2 << i);
  }
  EXPECT_GT(err.back(), 1e-13);  // still well above round-off
}

// --- (c) Continuous mode ------------------------------------------------------------------

// The continuous closed loop x' = f(x, u(t, x)) with u from the documented law, by RK4,
// written here: observer none, DHRL, the matched plant and xd = sin(2 t).
TEST(SimulateContinuous, MatchesTheClosedLoopOdeWithoutObserver) {
  const double T = 1e-2, c1 = 3.0;
  const int substeps = 2;
  const Dhrl<double> law({.k1 = 5, .k2 = 0.5, .a = 1, .b = 0.5});
  const Matched plant;
  auto u_of = [&](double t, const std::array<double, 2>& x) {
    const Reference<double> r = sine(t, 1.0, 2.0);
    const double e1 = r.xd - x[0], e2 = r.xd_dot - x[1];
    return c1 * e2 + r.xd_ddot - law(c1 * e1 + e2);
  };
  auto f = [&](double t, const std::array<double, 2>& x) { return plant.f(x, u_of(t, x)); };
  const auto rows = matched_dhrl_run(substeps, T, Mode::kContinuous);
  std::array<double, 2> x{0.0, 0.0};
  const double h = T / substeps;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double t = static_cast<double>(k) * T;
    ASSERT_NEAR(rows[k].x1, x[0], 1e-12 * (1 + std::abs(x[0]))) << "row " << k;
    ASSERT_NEAR(rows[k].x2, x[1], 1e-12 * (1 + std::abs(x[1]))) << "row " << k;
    ASSERT_NEAR(rows[k].u, u_of(t, x), 1e-10 * (1 + std::abs(rows[k].u))) << "row " << k;
    for (int j = 0; j < substeps; ++j) x = rk4_step(f, t + j * h, x, h);
  }
}

// The same with the reduced-order ESO inside the ODE:
//   z' = -w0 z - w0^2 e2 + w0 (b0 u - xd''),  e3_hat = z + w0 e2,  z(0) = e3_hat0 - w0 e2(0).
// With xd = sin(2 t) and x(0) = 0, e2(0) = 2: the observer must start at its first sample.
TEST(SimulateContinuous, MatchesTheClosedLoopOdeWithReso) {
  const double T = 1e-2, c1 = 3.0, w0 = 10.0, b0 = 1.0, e3_hat0 = 0.5;
  const int substeps = 2;
  const Brl<double> law({.epsilon = 10, .a = 0.5});
  const Matched plant;
  using State = std::array<double, 3>;  // x1, x2, z
  struct Out {
    double u, e3_hat;
  };
  auto command = [&](double t, const State& x) {
    const Reference<double> r = sine(t, 1.0, 2.0);
    const double e1 = r.xd - x[0], e2 = r.xd_dot - x[1];
    const double e3_hat = x[2] + w0 * e2;
    return Out{(c1 * e2 + r.xd_ddot + e3_hat - law(c1 * e1 + e2)) / b0, e3_hat};
  };
  auto f = [&](double t, const State& x) {
    const Reference<double> r = sine(t, 1.0, 2.0);
    const double u = command(t, x).u, e2 = r.xd_dot - x[1];
    const auto d = plant.f({x[0], x[1]}, u);
    return State{d[0], d[1], -w0 * x[2] - w0 * w0 * e2 + w0 * (b0 * u - r.xd_ddot)};
  };
  SimConfig cfg = run_config(2.0, T);
  cfg.substeps = substeps;
  cfg.mode = Mode::kContinuous;
  PaperPlant pp(PaperPlantKind::kMatched, 1.0, {0.0, 0.0});
  SineReference ref(1.0, 2.0, 0.0, 0.0);
  auto ctl = make_controller({.c1 = c1, .b0 = b0}, BrlParams<double>{.epsilon = 10, .a = 0.5},
                             ResoParams<double>{.omega0 = w0, .e3_hat0 = e3_hat0});
  SimStatus st;
  const auto rows = collect(pp, ref, *ctl, cfg, &st);
  ASSERT_TRUE(st.ok()) << st.message;
  State x{0.0, 0.0, e3_hat0 - w0 * (sine(0.0, 1.0, 2.0).xd_dot - 0.0)};
  const double h = T / substeps;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double t = static_cast<double>(k) * T;
    const Out o = command(t, x);
    ASSERT_NEAR(rows[k].e3_hat, o.e3_hat, 1e-9 * (1 + std::abs(o.e3_hat))) << "row " << k;
    ASSERT_NEAR(rows[k].x1, x[0], 1e-12 * (1 + std::abs(x[0]))) << "row " << k;
    ASSERT_NEAR(rows[k].u, o.u, 1e-9 * (1 + std::abs(o.u))) << "row " << k;
    for (int j = 0; j < substeps; ++j) x = rk4_step(f, t + j * h, x, h);
  }
}

// The LESO inside the ODE from x1(0) = 0.4: it must start at z = (y(0), 0, 0) and the
// command uses its rate estimate z2 and e3_hat = -z3:
//   z1' = z2 + 3 w0 (y - z1), z2' = z3 + b0 u + 3 w0^2 (y - z1), z3' = w0^3 (y - z1).
TEST(SimulateContinuous, MatchesTheClosedLoopOdeWithLeso) {
  const double T = 1e-3, c1 = 10.0, w0 = 40.0, b0 = 1.0;
  const Sprl<double> law({.epsilon = 30, .alpha = 0.5, .delta = 0.5});
  const Matched plant;
  using State = std::array<double, 5>;  // x1, x2, z1, z2, z3
  auto command = [&](double t, const State& x) {
    const Reference<double> r = sine(t);
    const double e1 = r.xd - x[0], e2 = r.xd_dot - x[3];
    return (c1 * e2 + r.xd_ddot - x[4] - law(c1 * e1 + e2)) / b0;
  };
  auto f = [&](double t, const State& x) {
    const double u = command(t, x), innovation = x[0] - x[2];
    const auto d = plant.f({x[0], x[1]}, u);
    return State{d[0], d[1], x[3] + 3 * w0 * innovation, x[4] + b0 * u + 3 * w0 * w0 * innovation,
                 w0 * w0 * w0 * innovation};
  };
  SimConfig cfg = run_config(1.0, T);
  cfg.mode = Mode::kContinuous;
  PaperPlant pp(PaperPlantKind::kMatched, 1.0, {0.4, 0.0});
  SineReference ref(1.0, 1.0, 0.0, 0.0);
  auto ctl = make_controller({.c1 = c1, .b0 = b0}, SprlParams<double>{.epsilon = 30},
                             LesoParams<double>{.omega0 = w0});
  SimStatus st;
  const auto rows = collect(pp, ref, *ctl, cfg, &st);
  ASSERT_TRUE(st.ok()) << st.message;
  State x{0.4, 0.0, 0.4, 0.0, 0.0};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double t = static_cast<double>(k) * T;
    ASSERT_NEAR(rows[k].e3_hat, -x[4], 1e-9 * (1 + std::abs(x[4]))) << "row " << k;
    ASSERT_NEAR(rows[k].u, command(t, x), 1e-9 * (1 + std::abs(rows[k].u))) << "row " << k;
    ASSERT_NEAR(rows[k].x1, x[0], 1e-12) << "row " << k;
    // The trace's e2 is the true one, not the estimate.
    ASSERT_NEAR(rows[k].e2, sine(t).xd_dot - x[1], 1e-12) << "row " << k;
    x = rk4_step(f, t, x, T);
  }
}

TEST(SimulateContinuous, SampledLoopConvergesToItAsTheSampleTimeShrinks) {
  // Continuous reference: T = 1 ms with 4 substeps (its own RK4 error is ~1e-13).
  const auto cont = matched_dhrl_run(4, 1e-3, Mode::kContinuous);
  std::vector<double> diff;
  for (const int stride : {8, 4, 2}) {
    const double T = 1e-3 * stride;
    const auto sampled = matched_dhrl_run(1, T);
    // Compare at the common instants t = 8 ms * j.
    diff.push_back(max_x1_difference(sampled, cont, 8 / stride, 8));
  }
  for (std::size_t i = 0; i + 1 < diff.size(); ++i) {
    const double ratio = diff[i + 1] / diff[i];
    EXPECT_GT(ratio, 0.35) << "differences " << diff[i] << " -> " << diff[i + 1];
    EXPECT_LT(ratio, 0.65) << "differences " << diff[i] << " -> " << diff[i + 1];
  }
}

// --- (d) Divergence ----------------------------------------------------------------------

TEST(SimulateDivergence, FiniteTimeBlowUpStopsWithTheTimeAndAllRowsDelivered) {
  // x2' = x2^3 + u with |u| <= 0.1 from x2(0) = 1 blows up near t = 1/2.
  ExpressionPlant plant({.g = "0", .h = "x2*x2*x2", .g_dot = "", .parameters = {}}, 1.0,
                        {0.0, 1.0});
  StepReference ref(0.0, 0.0);
  auto ctl =
      make_controller({.c1 = 1, .u_max = 0.1}, CrlParams<double>{.epsilon = 1}, NoObserverParams{});
  const SimConfig cfg = run_config(5.0, 1e-3);
  SimStatus st;
  const auto rows = collect(plant, ref, *ctl, cfg, &st);
  EXPECT_FALSE(st.ok());
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(static_cast<long>(rows.size()), st.samples);
  EXPECT_DOUBLE_EQ(rows.back().t, st.stop_time);
  EXPECT_LT(st.stop_time, 0.6);
  EXPECT_GT(st.stop_time, 0.3);
  // "stopped at t = <time> s: state ... not finite | exceeds the bound ..."
  ASSERT_EQ(st.message.rfind("stopped at t = ", 0), 0u) << st.message;
  const double t_stop = std::strtod(st.message.c_str() + 15, nullptr);
  EXPECT_NEAR(t_stop, st.stop_time + cfg.sample_time, 1e-6 * t_stop) << st.message;
  EXPECT_TRUE(st.message.find("not finite") != std::string::npos ||
              st.message.find("exceeds the bound") != std::string::npos)
      << st.message;
  // Every delivered row is finite and within the bound.
  for (const auto& r : rows) {
    EXPECT_TRUE(std::isfinite(r.x2));
    EXPECT_LE(std::abs(r.x2), cfg.state_bound);
  }
}

TEST(SimulateDivergence, WrongSignOfB0ExceedsTheBound) {
  PaperPlant plant(PaperPlantKind::kNominal, 1.0, {0.0, 0.0});
  StepReference ref(1.0, 0.0);
  auto ctl = make_controller({.c1 = 10, .b0 = -1.0}, BrlParams<double>{.epsilon = 30, .a = 0.5},
                             NoObserverParams{});
  SimConfig cfg = run_config(10.0, 1e-3);
  cfg.state_bound = 1e3;
  SimStatus st;
  const auto rows = collect(plant, ref, *ctl, cfg, &st);
  EXPECT_FALSE(st.ok());
  EXPECT_EQ(st.reason, StopReason::kStateBound);
  EXPECT_EQ(st.channel, -1);
  EXPECT_EQ(st.faults, 0u);
  EXPECT_NE(st.message.find("exceeds the bound 1000"), std::string::npos) << st.message;
  EXPECT_EQ(static_cast<long>(rows.size()), st.samples);
  EXPECT_LT(st.samples, sample_count(cfg));
}

TEST(SimulateDivergence, NonFiniteDerivativeIsReportedAsNotFinite) {
  // h = sqrt(x1 - 1) is NaN at x1 = 0: the state is NaN after the first period.
  ExpressionPlant plant({.g = "0", .h = "sqrt(x1 - 1)", .g_dot = "", .parameters = {}}, 1.0,
                        {0.0, 0.0});
  StepReference ref(0.0, 0.0);
  auto ctl = make_controller({.c1 = 1}, CrlParams<double>{.epsilon = 1}, NoObserverParams{});
  const SimConfig cfg = run_config(1.0, 1e-2);
  SimStatus st;
  const auto rows = collect(plant, ref, *ctl, cfg, &st);
  EXPECT_FALSE(st.ok());
  EXPECT_EQ(rows.size(), 1u);
  EXPECT_EQ(st.samples, 1);
  EXPECT_EQ(st.reason, StopReason::kStateNotFinite);
  EXPECT_EQ(st.fault_time, 0.01);
  EXPECT_NE(st.message.find("stopped at t = 0.01 s"), std::string::npos) << st.message;
  EXPECT_NE(st.message.find("is not finite"), std::string::npos) << st.message;
}

TEST(SimulateDivergence, ControllerFaultStopsAtTheBadSample) {
  // xd = sqrt(0.5 - t) is NaN for t > 0.5; at t = 0.5 its central-difference derivative
  // reaches past 0.5, so the controller faults there.
  PaperPlant plant(PaperPlantKind::kNominal, 1.0, {0.0, 0.0});
  ExpressionReference ref("sqrt(0.5 - t)", "", "");
  auto ctl = make_controller({.c1 = 5}, CrlParams<double>{.epsilon = 5}, NoObserverParams{});
  for (const Mode mode : {Mode::kSampled, Mode::kContinuous}) {
    SimConfig cfg = run_config(1.0, 1e-2);
    cfg.mode = mode;
    ctl->reset();
    SimStatus st;
    const auto rows = collect(plant, ref, *ctl, cfg, &st);
    EXPECT_FALSE(st.ok());
    EXPECT_EQ(st.reason, StopReason::kControllerFault);
    EXPECT_EQ(st.channel, 0);
    EXPECT_EQ(st.faults, static_cast<unsigned>(kFaultReference));
    EXPECT_NEAR(st.fault_time, 0.5, 1e-12);
    // Continuous mode meets the bad reference first at the last RK4 stage of the step
    // that ends at t = 0.5; sampled mode at the sample t = 0.5.
    EXPECT_EQ(st.message, mode == Mode::kSampled
                              ? "stopped at t = 0.5 s: controller fault: non-finite reference"
                              : "stopped at t = 0.5 s: controller fault at an RK4 stage: "
                                "non-finite reference")
        << "mode " << static_cast<int>(mode);
    // Rows up to t = 0.49.
    EXPECT_EQ(static_cast<long>(rows.size()), st.samples);
    ASSERT_FALSE(rows.empty());
    EXPECT_NEAR(rows.back().t, 0.49, 1e-12);
  }
}

// --- (e) The unmatched plant's lumped disturbance ------------------------------------------

TEST(SimulateUnmatched, TraceE3IsMinusGDotPlusH) {
  PaperPlant plant(PaperPlantKind::kUnmatched, 1.0, {0.0, 0.0});
  SineReference ref(1.0, 1.0, 0.0, 0.0);
  auto ctl = make_controller({.c1 = 10}, BrlParams<double>{.epsilon = 30, .a = 0.5},
                             ResoParams<double>{.omega0 = 10});
  const SimConfig cfg = run_config(3.0, 1e-3);
  const auto rows = collect(plant, ref, *ctl, cfg);
  ASSERT_EQ(rows.size(), 3000u);
  double max_dev = 0.0;
  for (const auto& r : rows) {
    const double g_dot = std::cos(r.x1) * (r.x2 + std::sin(r.x1));
    const double h = 10.0 * std::sin(0.5 * r.x1) + std::cos(r.x2);
    ASSERT_NEAR(r.e3, -(g_dot + h), 1e-14 * (1 + std::abs(r.e3)));
    // e1, e2 and s are the true tracking quantities, with x1' = x2 + g.
    const Reference<double> xr = sine(r.t);
    ASSERT_NEAR(r.e1, xr.xd - r.x1, 1e-15);
    ASSERT_NEAR(r.e2, xr.xd_dot - (r.x2 + std::sin(r.x1)), 1e-14);
    ASSERT_NEAR(r.s, 10.0 * r.e1 + r.e2, 1e-13);
    max_dev = std::max(max_dev, std::abs(r.x2 - (r.x2 + std::sin(r.x1))));
  }
  EXPECT_GT(max_dev, 0.1);  // g is really there
  // The observer follows e3 once its transient is over (|e_d| <= sup|e3'| / w0 + ...).
  double late = 0.0;
  for (std::size_t k = 1000; k < rows.size(); ++k)
    late = std::max(late, std::abs(rows[k].e3 - rows[k].e3_hat));
  EXPECT_LT(late, 1.0);
}

// --- (f) LESO sees the output only -------------------------------------------------------

// Forwards to a real controller and records the measurements the loop passes.
class Spy final : public AnyController {
 public:
  explicit Spy(std::unique_ptr<AnyController> inner) : inner_(std::move(inner)) {}
  double update(const Reference<double>& r, const Measurement<double>& m, double dt) override {
    seen.push_back(m);
    return inner_->update(r, m, dt);
  }
  const ControllerState<double>& state() const override { return inner_->state(); }
  const ControllerParams<double>& params() const override { return inner_->params(); }
  unsigned faults() const override { return inner_->faults(); }
  void reset() override { inner_->reset(); }
  double law(double s) const override { return inner_->law(s); }
  bool needs_rate() const override { return inner_->needs_rate(); }
  bool reads_model_e3() const override { return inner_->reads_model_e3(); }
  std::size_t observer_states() const override { return inner_->observer_states(); }
  void get_observer_state(std::span<double> out) const override { inner_->get_observer_state(out); }
  void set_observer_state(std::span<const double> in) override { inner_->set_observer_state(in); }
  void start_observer(const ObserverSignals<double>& sig) override { inner_->start_observer(sig); }
  void observer_rates(const ObserverSignals<double>& sig, double u,
                      std::span<double> out) const override {
    inner_->observer_rates(sig, u, out);
  }
  Evaluation evaluate(const Reference<double>& r, const Measurement<double>& m) override {
    Evaluation ev = inner_->evaluate(r, m);
    if (evaluate_calls++ == fault_at_evaluate) ev.fault = kFaultEstimate;
    return ev;
  }
  std::vector<Measurement<double>> seen;
  long fault_at_evaluate = -1;  ///< evaluate() call that reports a fault, -1: none
  long evaluate_calls = 0;

 private:
  std::unique_ptr<AnyController> inner_;
};

// A spy on BRL (c1 = 10, eps = 30, a = 0.5) with `observer`.
Spy brl_spy(const ObserverConfig& observer) {
  return Spy(make_controller({.c1 = 10}, BrlParams<double>{.epsilon = 30, .a = 0.5}, observer));
}

// The rows of `spy` on the paper plant `kind` tracking sin(t) for `duration` s at 1 ms.
std::vector<TraceRow> spied_run(Spy& spy, PaperPlantKind kind, double duration,
                                Mode mode = Mode::kSampled, SimStatus* status = nullptr) {
  PaperPlant plant(kind, 1.0, {0.0, 0.0});
  SineReference ref(1.0, 1.0, 0.0, 0.0);
  SimConfig cfg = run_config(duration, 1e-3);
  cfg.mode = mode;
  return collect(plant, ref, spy, cfg, status);
}

TEST(SimulateLeso, LoopPassesNoRateAndTheLoopStillTracks) {
  Spy spy = brl_spy(LesoParams<double>{.omega0 = 50});
  SimStatus st;
  const auto rows = spied_run(spy, PaperPlantKind::kMatched, 6.0, Mode::kSampled, &st);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(spy.seen.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ASSERT_TRUE(std::isnan(spy.seen[k].y_dot)) << "row " << k;
    ASSERT_EQ(spy.seen[k].y, rows[k].x1);
  }
  double late = 0.0;
  for (std::size_t k = 4000; k < rows.size(); ++k) late = std::max(late, std::abs(rows[k].e1));
  EXPECT_LT(late, 1e-2);
}

TEST(SimulateLeso, RateObserversGetTheMeasuredRate) {
  Spy spy = brl_spy(ResoParams<double>{.omega0 = 10});
  const auto rows = spied_run(spy, PaperPlantKind::kUnmatched, 0.5);
  ASSERT_EQ(spy.seen.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k)
    ASSERT_EQ(spy.seen[k].y_dot, rows[k].x2 + std::sin(rows[k].x1)) << "row " << k;
}

TEST(SimulateContinuous, AFaultAtAnRk4StageStopsTheRun) {
  // Continuous mode evaluates the controller at t = 0 (observer start), at each sample and
  // at each of the 4 RK4 stages: call 1 + 5 k + 2 is the second stage of sample k.
  Spy spy = brl_spy(ResoParams<double>{.omega0 = 10});
  spy.fault_at_evaluate = 1 + 5 * 3 + 2;
  SimStatus st;
  const auto rows = spied_run(spy, PaperPlantKind::kMatched, 0.1, Mode::kContinuous, &st);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message.find("controller fault at an RK4 stage: non-finite disturbance "
                            "estimate or command"),
            std::string::npos)
      << st.message;
  EXPECT_NE(st.message.find("stopped at t = 0.0035 s"), std::string::npos) << st.message;
  EXPECT_EQ(rows.size(), 4u);  // samples 0 .. 3 were delivered before the void step
}

// --- Several channels ----------------------------------------------------------------------

// Two independent double integrators x1' = x2, x2' = u_c that record the u_prev every
// sample receives; channel b's measured y is NaN from t = nan_b_from on.
class TwoIntegrators final : public Plant {
 public:
  int channels() const override { return 2; }
  std::string channel_name(int c) const override { return c == 0 ? "a" : "b"; }
  std::size_t state_size() const override { return 4; }
  std::vector<double> initial_state() const override { return {0.5, 0.0, -0.5, 0.0}; }
  double nominal_b(int) const override { return 1.0; }
  void derivative(double, std::span<const double> x, std::span<const double> u,
                  std::span<double> dx) const override {
    dx[0] = x[1];
    dx[1] = u[0];
    dx[2] = x[3];
    dx[3] = u[1];
  }
  ChannelSample sample(int c, double t, std::span<const double> x,
                       std::span<const double> u_prev) override {
    seen.push_back({c, t, u_prev[0], u_prev[1]});
    ChannelSample s;
    const auto i = static_cast<std::size_t>(2 * c);
    s.y = s.x1 = x[i];
    s.y_dot = s.x1_dot = s.x2 = x[i + 1];
    s.e3 = 0.0;
    if (c == 1 && t >= nan_b_from) s.y = NAN;
    return s;
  }
  double nan_b_from = INFINITY;
  struct Seen {
    int channel;
    double t, u0, u1;
  };
  std::vector<Seen> seen;
};

TEST(SimulateChannels, EveryChannelIsSampledWithTheCommandsOfThePreviousPeriod) {
  TwoIntegrators plant;
  StepReference ref(1.0, 0.0);
  auto c0 = make_controller({.c1 = 5}, BrlParams<double>{.epsilon = 5}, NoObserverParams{});
  auto c1 = make_controller({.c1 = 3}, CrlParams<double>{.epsilon = 2}, NoObserverParams{});
  const SimConfig cfg = run_config(0.2, 1e-2);
  std::vector<std::vector<TraceRow>> rows(2);
  const SimStatus st = simulate(plant, ref, {c0.get(), c1.get()}, cfg,
                                [&](int c, const TraceRow& r) { rows[c].push_back(r); });
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(rows[0].size(), 20u);
  ASSERT_EQ(rows[1].size(), 20u);
  ASSERT_EQ(plant.seen.size(), 40u);
  for (const auto& s : plant.seen) {
    const auto k = static_cast<std::size_t>(std::lround(s.t / cfg.sample_time));
    const double u0 = k == 0 ? 0.0 : rows[0][k - 1].u, u1 = k == 0 ? 0.0 : rows[1][k - 1].u;
    EXPECT_EQ(s.u0, u0) << "channel " << s.channel << " at sample " << k;
    EXPECT_EQ(s.u1, u1) << "channel " << s.channel << " at sample " << k;
  }
  // The two loops are independent: channel b follows its own closed loop, x1(0) = -0.5.
  EXPECT_EQ(rows[1][0].x1, -0.5);
  // s = 3 (1 + 0.5) > 0 and e2 = xd'' = 0: u = -law(s) = eps = 2.
  EXPECT_EQ(rows[1][0].u, 2.0);
}

TEST(SimulateChannels, AFaultNamesTheChannelWhoseControllerFaulted) {
  // Channel b's measurement turns NaN at t = 0.05 s: its controller holds and faults.
  TwoIntegrators plant;
  plant.nan_b_from = 0.05;
  StepReference ref(1.0, 0.0);
  auto c0 = make_controller({.c1 = 5}, BrlParams<double>{.epsilon = 5}, NoObserverParams{});
  auto c1 = make_controller({.c1 = 5}, BrlParams<double>{.epsilon = 5}, NoObserverParams{});
  const SimStatus st = simulate(plant, ref, {c0.get(), c1.get()}, run_config(0.2, 1e-2),
                                [](int, const TraceRow&) {});
  EXPECT_EQ(st.reason, StopReason::kControllerFault);
  EXPECT_EQ(st.channel, 1);
  EXPECT_EQ(st.message,
            "stopped at t = 0.05 s: controller of channel b fault: non-finite measurement");
}

// --- References --------------------------------------------------------------------------

TEST(SimulateReference, ExpressionDerivativesByCentralDifferencesAreAccurate) {
  const ExpressionReference numeric("0.5*sin(2*t) + t*t", "", "");
  const ExpressionReference first("0.5*sin(2*t) + t*t", "cos(2*t) + 2*t", "");
  const ExpressionReference given("0.5*sin(2*t) + t*t", "cos(2*t) + 2*t", "-2*sin(2*t) + 2");
  for (double t = 0.0; t < 5.0; t += 0.37) {
    const double xd = 0.5 * std::sin(2 * t) + t * t, v = std::cos(2 * t) + 2 * t,
                 a = -2 * std::sin(2 * t) + 2;
    for (const auto* r : {&numeric, &first, &given}) EXPECT_NEAR(r->at(t).xd, xd, 1e-14);
    EXPECT_NEAR(numeric.at(t).xd_dot, v, 1e-7);
    EXPECT_NEAR(numeric.at(t).xd_ddot, a, 1e-6);
    EXPECT_NEAR(first.at(t).xd_dot, v, 1e-14);
    EXPECT_NEAR(first.at(t).xd_ddot, a, 1e-7);
    EXPECT_NEAR(given.at(t).xd_ddot, a, 1e-14);
    const Reference<double> s = SineReference(0.5, 2.0, 0.0, 0.0).at(t);
    EXPECT_NEAR(s.xd_dot, std::cos(2 * t), 1e-15);
    EXPECT_NEAR(s.xd_ddot, -2 * std::sin(2 * t), 1e-15);
  }
  const StepReference step(2.0, 0.5);
  EXPECT_EQ(step.at(0.49).xd, 0.0);
  EXPECT_EQ(step.at(0.5).xd, 2.0);
  EXPECT_EQ(step.at(0.7).xd_dot, 0.0);
}

TEST(SimulateReference, BadExpressionNamesWhichOne) {
  try {
    ExpressionReference("sin(t)", "cos(x)", "");
    FAIL() << "accepted an unknown variable";
  } catch (const ExpressionError& e) {
    EXPECT_EQ(e.which, "xd_dot");
    EXPECT_NE(std::string(e.what()).find("expression xd_dot = \"cos(x)\""), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace adrcsm::sim
