// adrcsm simulator: the sampled-data loop, written once for any plant and controller types.
//
// simulate() (simulate.hpp) runs it with the Plant and AnyController interfaces, or, for one
// controller on a single-channel plant, AnyController::simulate_alone() runs it with the
// controller's own law and observer types and the plant's most derived type (PlantRef):
// dispatch once per run, every call of the loop inlined. Both instantiations execute the
// same arithmetic in the same order, so their traces are identical bit for bit.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "instruments.hpp"
#include "plant.hpp"
#include "reference.hpp"
#include "run_types.hpp"

namespace adrcsm::sim::detail {

/// The faults' names, "non-finite measurement, bad sample time".
std::string fault_text(unsigned faults);

/// How a run ends: the status it returns, with the message filled in.
class RunEnd {
 public:
  SimStatus& status() { return status_; }

  /// Marks the sample whose row reached the sink.
  void delivered(long step, double t) {
    status_.samples = step + 1;
    status_.stop_time = t;
  }
  SimStatus stop(double t, StopReason reason, const std::string& why);
  /// The controller of `channel` (named `channel_name`, "" on a single-channel plant)
  /// reported `faults` at t ("where" adds " at an RK4 stage").
  SimStatus fault(double t, int channel, const std::string& channel_name, unsigned faults,
                  const char* where);
  /// After a step to t_next: whether every state is finite and within the bound (the hot
  /// path's check, false for NaN too); use bad_state() for the status when it is not.
  static bool state_ok(std::span<const double> x, double bound) {
    bool ok = true;
    for (const double v : x) ok &= std::abs(v) <= bound;
    return ok;
  }
  SimStatus bad_state(std::span<const double> x, double t_next, double bound);

 private:
  SimStatus status_;
};

/// Calls progress about every 1% of n steps.
class ProgressTicker {
 public:
  ProgressTicker(const Progress& progress, long n)
      : progress_(progress), n_(n), every_(std::max(1L, n / 100)), left_(every_) {}
  void tick(long step) {
    if (--left_ != 0) return;
    left_ = every_;
    if (progress_) progress_(static_cast<double>(step + 1) / static_cast<double>(n_));
  }

 private:
  const Progress& progress_;
  long n_, every_, left_;
};

inline TraceRow make_row(double t, const Reference<double>& r, const ChannelSample& cs, double c1,
                         double u, double e3_hat, double u_applied) {
  const double e1 = r.xd - cs.x1, e2 = r.xd_dot - cs.x1_dot;
  return {t, cs.x1, cs.x2, r.xd, e1, e2, c1 * e1 + e2, u, e3_hat, cs.e3, cs.y, cs.y_dot, u_applied};
}

/// What the sampled loop asks of a channel's controller: its gains (c1 for the trace's s),
/// whether it reads the measured rate and the plant's true e3, and one sampled update that
/// returns the command, the disturbance estimate and the faults together. AnyController
/// (every law and observer) is one.
template <class C>
concept LoopController = requires(C& c, const Reference<double>& r, const Measurement<double>& m,
                                  double dt) {
  { c.params().c1 } -> std::convertible_to<double>;
  { c.needs_rate() } -> std::convertible_to<bool>;
  { c.reads_model_e3() } -> std::convertible_to<bool>;
  { c.update_sample(r, m, dt).u } -> std::convertible_to<double>;
  { c.update_sample(r, m, dt).e3_hat } -> std::convertible_to<double>;
  { c.update_sample(r, m, dt).faults } -> std::convertible_to<unsigned>;
};

/// The loop's controllers: controllers[c] points to channel c's LoopController.
template <class Ctls>
concept LoopControllers = requires(const Ctls& cs, std::size_t c) {
  { cs.size() } -> std::convertible_to<std::size_t>;
  requires LoopController<std::remove_cvref_t<decltype(*cs[c])>>;
};

/// What the sampled loop asks of a plant: its channels and state, the sample of a channel,
/// the input it applies, and a step of its integration (Plant and its derived types).
template <class P>
concept LoopPlant = requires(P& p, const P& cp, int c, double t, std::span<double> x,
                             std::span<const double> u) {
  { cp.channels() } -> std::convertible_to<int>;
  { cp.channel_name(c) } -> std::convertible_to<std::string>;
  { cp.initial_state() } -> std::convertible_to<std::vector<double>>;
  { p.sample(c, t, x, u) } -> std::convertible_to<ChannelSample>;
  { p.input_at(c, t, x, u) } -> std::convertible_to<double>;
  p.step(t, t, x, u);
  p.want_disturbance(true);
};

/// One controller, as the loop indexes controllers.
template <class Ctl>
struct OneController {
  Ctl* ctl;
  static constexpr std::size_t size() { return 1; }
  Ctl* operator[](std::size_t) const { return ctl; }
};

/// Whether the trace or a controller needs the plant's true e3.
template <class Ctls>
bool wants_e3(const Ctls& controllers, const SimConfig& config) {
  bool want = config.record_e3;
  for (std::size_t c = 0; c < controllers.size(); ++c)
    want = want || controllers[c]->reads_model_e3();
  return want;
}

// In an optimised build (-O1 and up, -Og, -Os: __OPTIMIZE__) every call the loop makes that
// is known at compile time (the plant's sample and step, the controller, its law and
// observer) is inlined into it (docs/performance.md); an -O0 build (CMake's Debug, the
// sanitizer stage of scripts/test.sh) keeps the calls and compiles faster.
#if defined(__OPTIMIZE__)
#define ADRCSM_FLATTEN [[gnu::flatten]]
#else
#define ADRCSM_FLATTEN
#endif

/// Whether plant type P states its channel count and state size at compile time (the
/// two-state plants): the loop then keeps its state in std::array, where the compiler can
/// hold it in registers, instead of std::vector.
template <class P>
concept FixedSizePlant = requires {
  typename std::integral_constant<int, P::kChannels>;
  typename std::integral_constant<std::size_t, P::kStateSize>;
};

/// n values of E, in a std::array of N when N > 0, else in a std::vector.
template <class E, std::size_t N>
auto loop_storage(std::size_t n) {
  if constexpr (N > 0) {
    return std::array<E, N>{};
  } else {
    return std::vector<E>(n);
  }
}

/// The sampled-data loop (simulate.hpp, mode kSampled) for plant type P, reference type R
/// and a controller range Ctls (controllers[c] points to channel c's controller); io, when
/// given, the sensors and the actuator between them (instruments.hpp).
template <LoopPlant P, class R, LoopControllers Ctls>
ADRCSM_FLATTEN SimStatus sampled_loop(P& plant, const R& reference, const Ctls& controllers,
                                      const SimConfig& config, const TraceSink& sink,
                                      const Progress& progress, Instruments* io) {
  constexpr std::size_t kN = [] {
    if constexpr (FixedSizePlant<P>) return static_cast<std::size_t>(P::kChannels);
    return std::size_t{0};
  }();
  constexpr std::size_t kX = [] {
    if constexpr (FixedSizePlant<P>) return P::kStateSize;
    return std::size_t{0};
  }();
  const int nc = kN > 0 ? static_cast<int>(kN) : plant.channels();
  const long n = sample_count(config);
  const double T = config.sample_time;
  const double h = T / config.substeps;

  const std::vector<double> x0 = plant.initial_state();
  auto y = loop_storage<double, kX>(x0.size());
  if (x0.size() != y.size()) throw std::logic_error("plant state size differs from kStateSize");
  std::copy(x0.begin(), x0.end(), y.begin());
  // u: the controllers' commands; u_plant: the actuator's outputs, held over the period.
  auto u = loop_storage<double, kN>(nc), u_plant = loop_storage<double, kN>(nc),
       c1 = loop_storage<double, kN>(nc), e3_hat = loop_storage<double, kN>(nc);
  auto samples = loop_storage<ChannelSample, kN>(nc);
  auto needs_rate = loop_storage<char, kN>(nc);
  const int substeps = config.substeps;
  // Per-channel constants, read once.
  for (int c = 0; c < nc; ++c) {
    c1[c] = controllers[c]->params().c1;
    needs_rate[c] = controllers[c]->needs_rate();
  }
  plant.want_disturbance(wants_e3(controllers, config));

  RunEnd end;
  ProgressTicker ticker(progress, n);
  for (long step = 0; step < n; ++step) {
    const double t = static_cast<double>(step) * T;
    const auto r = reference.at(t);
    // Every channel is sampled with the commands held over the period that just ended,
    // before any controller computes its new one.
    for (int c = 0; c < nc; ++c) {
      samples[c] = plant.sample(c, t, y, u_plant);
      if (io) io->measure(c, t, samples[c]);
    }
    for (int c = 0; c < nc; ++c) {
      const ChannelSample& cs = samples[c];
      const Measurement<double> m{cs.y, needs_rate[c] ? cs.y_dot : NAN, cs.e3};
      const auto up = controllers[c]->update_sample(r, m, T);
      if (up.faults) return end.fault(t, c, plant.channel_name(c), up.faults, "");
      u[c] = up.u;
      e3_hat[c] = up.e3_hat;
      u_plant[c] = io ? io->actuate(c, u[c]) : u[c];  // every channel has been sampled
    }
    for (int c = 0; c < nc; ++c)
      sink(c, make_row(t, r, samples[c], c1[c], u[c], e3_hat[c], plant.input_at(c, t, y, u_plant)));
    for (int s = 0; s < substeps; ++s) plant.step(t + s * h, h, y, u_plant);
    end.delivered(step, t);
    if (!RunEnd::state_ok(y, config.state_bound))
      return end.bad_state(y, t + T, config.state_bound);
    ticker.tick(step);
  }
  return end.status();
}

}  // namespace adrcsm::sim::detail
