#include "simulate.hpp"

#include <cmath>
#include <optional>
#include <sstream>

#include "paper_plants.hpp"
#include "rk4.hpp"

namespace adrcsm::sim {
namespace {

std::string fault_text(unsigned f) {
  std::string out;
  auto add = [&](unsigned bit, const char* what) {
    if (f & bit) out += (out.empty() ? "" : ", ") + std::string(what);
  };
  add(kFaultMeasurement, "non-finite measurement");
  add(kFaultReference, "non-finite reference");
  add(kFaultSampleTime, "bad sample time");
  add(kFaultEstimate, "non-finite disturbance estimate or command");
  add(kFaultObserverRestart, "observer state not finite, restarted");
  return out;
}

std::string time_text(double t) {
  std::ostringstream os;
  os.precision(6);
  os << t;
  return os.str();
}

// Whether every state is finite and within the bound (the hot path's check).
bool state_ok(std::span<const double> x, double bound) {
  bool ok = true;
  for (const double v : x) ok &= std::abs(v) <= bound;  // false for NaN too
  return ok;
}

// Why x is unacceptable, or "" when it is fine.
std::string check_state(std::span<const double> x, double bound) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) return "state x[" + std::to_string(i) + "] is not finite";
    if (std::abs(x[i]) > bound) {
      std::ostringstream os;
      os << "state |x[" << i << "]| = " << std::abs(x[i]) << " exceeds the bound " << bound;
      return os.str();
    }
  }
  return "";
}

TraceRow make_row(double t, const Reference<double>& r, const ChannelSample& cs, double c1,
                  double u, double e3_hat) {
  const double e1 = r.xd - cs.x1, e2 = r.xd_dot - cs.x1_dot;
  return {t, cs.x1, cs.x2, r.xd, e1, e2, c1 * e1 + e2, u, e3_hat, cs.e3};
}

// The loop, for any plant type P and reference type R: instantiated for the interfaces
// (virtual calls) and for the final PaperPlant and SineReference, whose sample(), step()
// and at() then inline into the loop.
template <class P, class R>
SimStatus simulate_on(P& plant, const R& reference, const std::vector<AnyController*>& controllers,
                      const SimConfig& config, const TraceSink& sink,
                      const std::function<void(double)>& progress) {
  const int nc = plant.channels();
  const std::size_t nx = plant.state_size();
  const long n = sample_count(config);
  const double T = config.sample_time;
  const double h = T / config.substeps;
  const long progress_every = std::max(1L, n / 100);

  // Layout of the integrated vector: plant state, then each controller's observer state
  // (continuous mode only).
  std::vector<std::size_t> obs_offset(nc + 1, nx);
  if (config.mode == Mode::kContinuous)
    for (int c = 0; c < nc; ++c)
      obs_offset[c + 1] = obs_offset[c] + controllers[c]->observer_states();
  std::vector<double> y = plant.initial_state();
  y.resize(obs_offset[nc], 0.0);
  std::vector<double> k[4], tmp(y.size());
  for (auto& v : k) v.assign(y.size(), 0.0);
  std::vector<double> u(nc, 0.0), u_stage(nc, 0.0), u_prev_stage(nc, 0.0);
  std::vector<ChannelSample> samples(nc);

  bool want_e3 = config.record_e3;
  for (const auto* c : controllers) want_e3 = want_e3 || c->reads_model_e3();
  plant.want_disturbance(want_e3);

  SimStatus status;
  auto stop = [&](double t, StopReason reason, const std::string& why) {
    status.reason = reason;
    status.fault_time = t;
    status.message = "stopped at t = " + time_text(t) + " s: " + why;
    return status;
  };
  auto fault_stop = [&](double t, int channel, unsigned faults, const char* where) {
    status.channel = channel;
    status.faults = faults;
    return stop(
        t, StopReason::kControllerFault,
        "controller " + std::to_string(channel) + " fault" + where + ": " + fault_text(faults));
  };

  auto plant_state = [&](std::span<const double> v) { return v.subspan(0, nx); };
  // Continuous mode: the first controller fault at an RK4 stage (the step is then void).
  struct StageFault {
    int channel;
    unsigned fault;
    double t;
  };
  std::optional<StageFault> stage_fault;
  // Continuous mode: the controllers' commands at (t, v), observers set from v.
  auto continuous_commands = [&](double t, std::span<const double> v,
                                 std::vector<AnyController::Evaluation>* evals) {
    // Every channel sees the commands of the previous stage; the new ones apply together.
    const auto r = reference.at(t);
    u_prev_stage = u_stage;
    for (int c = 0; c < nc; ++c) {
      auto* ctl = controllers[c];
      ctl->set_observer_state(v.subspan(obs_offset[c], obs_offset[c + 1] - obs_offset[c]));
      const ChannelSample cs = plant.sample(c, t, plant_state(v), u_prev_stage);
      const auto ev = ctl->evaluate(r, {cs.x1, cs.x1_dot, cs.e3});
      u_stage[c] = ev.fault ? u_prev_stage[c] : ev.state.u;
      if (ev.fault && !stage_fault) stage_fault = {c, ev.fault, t};
      if (evals) (*evals)[c] = ev;
    }
  };
  std::vector<AnyController::Evaluation> evals(nc);
  auto continuous_rhs = [&](double t, const std::vector<double>& v, std::vector<double>& dv) {
    continuous_commands(t, v, &evals);
    plant.derivative(t, plant_state(v), u_stage, std::span<double>(dv).subspan(0, nx));
    for (int c = 0; c < nc; ++c)
      controllers[c]->observer_rates(
          evals[c].signals, u_stage[c],
          std::span<double>(dv).subspan(obs_offset[c], obs_offset[c + 1] - obs_offset[c]));
  };

  if (config.mode == Mode::kContinuous) {
    // Start every observer from the first sample (RESO: z(0) = e3_hat(0) - w0 e2(0)).
    const auto r0 = reference.at(0.0);
    for (int c = 0; c < nc; ++c) {
      const ChannelSample cs = plant.sample(c, 0.0, plant_state(y), u);
      controllers[c]->start_observer(
          controllers[c]->evaluate(r0, {cs.x1, cs.x1_dot, cs.e3}).signals);
      controllers[c]->get_observer_state(
          std::span<double>(y).subspan(obs_offset[c], obs_offset[c + 1] - obs_offset[c]));
    }
  }

  // Per-channel constants, read once rather than through a virtual call per sample.
  std::vector<double> c1(nc), e3_hat(nc);
  std::vector<char> needs_rate(nc);
  for (int c = 0; c < nc; ++c) {
    c1[c] = controllers[c]->params().c1;
    needs_rate[c] = controllers[c]->needs_rate();
  }
  long until_progress = progress_every;

  for (long step = 0; step < n; ++step) {
    const double t = static_cast<double>(step) * T;
    const auto r = reference.at(t);
    if (config.mode == Mode::kSampled) {
      // Every channel is sampled with the commands held over the period that just ended,
      // before any controller computes its new one.
      for (int c = 0; c < nc; ++c) samples[c] = plant.sample(c, t, plant_state(y), u);
      for (int c = 0; c < nc; ++c) {
        const ChannelSample& cs = samples[c];
        const Measurement<double> m{cs.y, needs_rate[c] ? cs.y_dot : NAN, cs.e3};
        const AnyController::Update up = controllers[c]->update_sample(r, m, T);
        if (up.faults) return fault_stop(t, c, up.faults, "");
        u[c] = up.u;
        e3_hat[c] = up.e3_hat;
      }
      for (int c = 0; c < nc; ++c) sink(c, make_row(t, r, samples[c], c1[c], u[c], e3_hat[c]));
      for (int s = 0; s < config.substeps; ++s) plant.step(t + s * h, h, y, u);
    } else {
      continuous_commands(t, y, &evals);
      for (int c = 0; c < nc; ++c) {
        if (evals[c].fault) return fault_stop(t, c, evals[c].fault, "");
        u[c] = evals[c].state.u;
        const ChannelSample cs = plant.sample(c, t, plant_state(y), u);
        sink(c, make_row(t, r, cs, controllers[c]->params().c1, u[c], evals[c].state.e3_hat));
      }
      status.samples = step + 1;  // the row is out; the step may still fail
      status.stop_time = t;
      for (int s = 0; s < config.substeps; ++s) {
        rk4_step(continuous_rhs, t + s * h, h, y.size(), y, k, tmp);
        if (stage_fault)
          return fault_stop(stage_fault->t, stage_fault->channel, stage_fault->fault,
                            " at an RK4 stage");
      }
    }
    status.samples = step + 1;
    status.stop_time = t;
    if (!state_ok(y, config.state_bound)) {
      bool finite = true;
      for (const double v : y) finite = finite && std::isfinite(v);
      return stop(t + T, finite ? StopReason::kStateBound : StopReason::kStateNotFinite,
                  check_state(y, config.state_bound));
    }
    if (--until_progress == 0) {
      until_progress = progress_every;
      if (progress) progress(static_cast<double>(step + 1) / static_cast<double>(n));
    }
  }
  return status;
}

}  // namespace

const char* reason_key(StopReason reason) {
  switch (reason) {
    case StopReason::kCompleted:
      return "completed";
    case StopReason::kStateNotFinite:
      return "state-not-finite";
    case StopReason::kStateBound:
      return "state-bound";
    case StopReason::kControllerFault:
      return "controller-fault";
  }
  return "";
}

long sample_count(const SimConfig& config) {
  return std::lround(config.duration / config.sample_time);
}

SimStatus simulate(Plant& plant, const ReferenceSignal& reference,
                   const std::vector<AnyController*>& controllers, const SimConfig& config,
                   const TraceSink& sink, const std::function<void(double)>& progress) {
  auto with_plant = [&](const auto& ref) {
    if (auto* paper = dynamic_cast<PaperPlant*>(&plant))
      return simulate_on(*paper, ref, controllers, config, sink, progress);
    return simulate_on(plant, ref, controllers, config, sink, progress);
  };
  if (const auto* sine = dynamic_cast<const SineReference*>(&reference)) return with_plant(*sine);
  return with_plant(reference);
}

}  // namespace adrcsm::sim
