#include "simulate.hpp"

#include <cmath>
#include <optional>
#include <sstream>

#include "loop.hpp"
#include "rk4.hpp"
#include "text.hpp"

namespace adrcsm::sim {
namespace detail {

std::string fault_text(unsigned f) {
  std::string out;
  auto add = [&](unsigned bit, const char* what) {
    if (f & bit) out += (out.empty() ? "" : ", ") + std::string(what);
  };
  add(kFaultMeasurement, "non-finite measurement");
  add(kFaultReference, "non-finite reference");
  add(kFaultSampleTime, "bad sample time");
  add(kFaultEstimate, "non-finite disturbance estimate or command");
  add(kFaultObserverRestart, "observer state out of range or its estimate not finite, restarted");
  return out;
}

SimStatus RunEnd::stop(double t, StopReason reason, const std::string& why) {
  status_.reason = reason;
  status_.fault_time = t;
  status_.message = "stopped at t = " + six_digits(t) + " s: " + why;
  return status_;
}

SimStatus RunEnd::fault(double t, int channel, const std::string& channel_name, unsigned faults,
                        const char* where) {
  status_.channel = channel;
  status_.faults = faults;
  const std::string who =
      channel_name.empty() ? "controller" : "controller of channel " + channel_name;
  return stop(t, StopReason::kControllerFault, who + " fault" + where + ": " + fault_text(faults));
}

SimStatus RunEnd::bad_state(std::span<const double> x, double t_next, double bound) {
  // A non-finite state is the stronger finding; name it before any state past the bound.
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      return stop(t_next, StopReason::kStateNotFinite,
                  "state x[" + std::to_string(i) + "] is not finite");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::abs(x[i]) > bound) {
      std::ostringstream os;
      os << "state |x[" << i << "]| = " << std::abs(x[i]) << " exceeds the bound " << bound;
      return stop(t_next, StopReason::kStateBound, os.str());
    }
  return status_;
}

}  // namespace detail
namespace {

// The continuous loop (simulate.hpp, mode kContinuous), through the interfaces.
SimStatus continuous_loop(Plant& plant, const ReferenceSignal& reference,
                          const std::vector<AnyController*>& controllers, const SimConfig& config,
                          const TraceSink& sink, const Progress& progress) {
  const int nc = plant.channels();
  const std::size_t nx = plant.state_size();
  const long n = sample_count(config);
  const double T = config.sample_time;
  const double h = T / config.substeps;

  // Layout of the integrated vector: plant state, then each controller's observer state.
  std::vector<std::size_t> obs_offset(nc + 1, nx);
  for (int c = 0; c < nc; ++c)
    obs_offset[c + 1] = obs_offset[c] + controllers[c]->observer_states();
  std::vector<double> y = plant.initial_state();
  y.resize(obs_offset[nc], 0.0);
  std::vector<double> k[4], tmp(y.size());
  for (auto& v : k) v.assign(y.size(), 0.0);
  std::vector<double> u(nc, 0.0), u_stage(nc, 0.0), u_prev_stage(nc, 0.0);
  plant.want_disturbance(detail::wants_e3(controllers, config));

  auto plant_state = [&](std::span<const double> v) { return v.subspan(0, nx); };
  auto observer_state = [&](auto v, int c) {
    return v.subspan(obs_offset[c], obs_offset[c + 1] - obs_offset[c]);
  };
  // The first controller fault at an RK4 stage (the step is then void).
  struct StageFault {
    int channel;
    unsigned fault;
    double t;
  };
  std::optional<StageFault> stage_fault;
  // The controllers' commands at (t, v), observers set from v. Every channel sees the
  // commands of the previous stage; the new ones apply together.
  std::vector<AnyController::Evaluation> evals(nc);
  auto commands = [&](double t, std::span<const double> v) {
    const auto r = reference.at(t);
    u_prev_stage = u_stage;
    for (int c = 0; c < nc; ++c) {
      auto* ctl = controllers[c];
      ctl->set_observer_state(observer_state(v, c));
      const ChannelSample cs = plant.sample(c, t, plant_state(v), u_prev_stage);
      evals[c] = ctl->evaluate(r, {cs.x1, cs.x1_dot, cs.e3});
      u_stage[c] = evals[c].fault ? u_prev_stage[c] : evals[c].state.u;
      if (evals[c].fault && !stage_fault) stage_fault = {c, evals[c].fault, t};
    }
  };
  auto rhs = [&](double t, const std::vector<double>& v, std::vector<double>& dv) {
    commands(t, v);
    plant.derivative(t, plant_state(v), u_stage, std::span<double>(dv).subspan(0, nx));
    for (int c = 0; c < nc; ++c)
      controllers[c]->observer_rates(evals[c].signals, u_stage[c],
                                     observer_state(std::span<double>(dv), c));
  };

  // Start every observer from the first sample (RESO: z(0) = e3_hat(0) - w0 e2(0)).
  const auto r0 = reference.at(0.0);
  for (int c = 0; c < nc; ++c) {
    const ChannelSample cs = plant.sample(c, 0.0, plant_state(y), u);
    controllers[c]->start_observer(controllers[c]->evaluate(r0, {cs.x1, cs.x1_dot, cs.e3}).signals);
    controllers[c]->get_observer_state(observer_state(std::span<double>(y), c));
  }

  detail::RunEnd end;
  detail::ProgressTicker ticker(progress, n);
  for (long step = 0; step < n; ++step) {
    const double t = static_cast<double>(step) * T;
    const auto r = reference.at(t);
    commands(t, y);
    for (int c = 0; c < nc; ++c) {
      if (evals[c].fault) return end.fault(t, c, plant.channel_name(c), evals[c].fault, "");
      u[c] = evals[c].state.u;
      const ChannelSample cs = plant.sample(c, t, plant_state(y), u);
      sink(c, detail::make_row(t, r, cs, controllers[c]->params().c1, u[c], evals[c].state.e3_hat,
                               plant.input_at(c, t, plant_state(y), u)));
    }
    end.delivered(step, t);  // the row is out; the step may still fail
    for (int s = 0; s < config.substeps; ++s) {
      rk4_step(rhs, t + s * h, h, y.size(), y, k, tmp);
      if (stage_fault)
        return end.fault(stage_fault->t, stage_fault->channel,
                         plant.channel_name(stage_fault->channel), stage_fault->fault,
                         " at an RK4 stage");
    }
    if (!detail::RunEnd::state_ok(y, config.state_bound))
      return end.bad_state(y, t + T, config.state_bound);
    ticker.tick(step);
  }
  return end.status();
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
    case StopReason::kInvalidDraw:
      return "invalid-draw";
  }
  return "";
}

long sample_count(const SimConfig& config) {
  return std::lround(config.duration / config.sample_time);
}

SimStatus simulate(Plant& plant, const ReferenceSignal& reference,
                   const std::vector<AnyController*>& controllers, const SimConfig& config,
                   const TraceSink& sink, const Progress& progress, Instruments* io) {
  if (config.mode == Mode::kContinuous) {
    if (io)
      throw std::invalid_argument(
          "simulate: sensors, the actuator's rate limit, dead zone and delay and the output "
          "disturbance act at samples; mode continuous has none");
    return continuous_loop(plant, reference, controllers, config, sink, progress);
  }
  if (io) io->reset();
  if (controllers.size() == 1 && plant.channels() == 1)
    return controllers[0]->simulate_alone(plant, reference, config, sink, progress, io);
  return detail::sampled_loop(plant, reference, controllers, config, sink, progress, io);
}

}  // namespace adrcsm::sim
