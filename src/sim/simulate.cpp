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

// The continuous loop (simulate.hpp, mode kContinuous), through the interfaces: the plant's
// state and every controller's observer state integrated together by RK4.
class ContinuousLoop {
 public:
  ContinuousLoop(Plant& plant, const ReferenceSignal& reference,
                 const std::vector<AnyController*>& controllers, const SimConfig& config)
      : plant_(plant),
        reference_(reference),
        controllers_(controllers),
        config_(config),
        nc_(plant.channels()),
        nx_(plant.state_size()),
        obs_offset_(nc_ + 1, nx_),
        u_(nc_, 0.0),
        u_stage_(nc_, 0.0),
        u_prev_stage_(nc_, 0.0),
        evals_(nc_) {
    // Layout of the integrated vector: plant state, then each controller's observer state.
    for (int c = 0; c < nc_; ++c)
      obs_offset_[c + 1] = obs_offset_[c] + controllers_[c]->observer_states();
    y_ = plant.initial_state();
    y_.resize(obs_offset_[nc_], 0.0);
    for (auto& v : k_) v.assign(y_.size(), 0.0);
    tmp_.resize(y_.size());
    plant.want_disturbance(detail::wants_e3(controllers, config));
  }

  SimStatus run(const TraceSink& sink, const Progress& progress) {
    start_observers();
    const long n = sample_count(config_);
    const double T = config_.sample_time, h = T / config_.substeps;
    const auto rhs = [this](double t, const std::vector<double>& v, std::vector<double>& dv) {
      derivative(t, v, dv);
    };
    detail::RunEnd end;
    detail::ProgressTicker ticker(progress, n);
    for (long step = 0; step < n; ++step) {
      const double t = static_cast<double>(step) * T;
      const auto r = reference_.at(t);
      commands(t, y_);
      for (int c = 0; c < nc_; ++c) {
        if (evals_[c].fault) return end.fault(t, c, plant_.channel_name(c), evals_[c].fault, "");
        u_[c] = evals_[c].state.u;
        const ChannelSample cs = plant_.sample(c, t, plant_state(y_), u_);
        sink(c,
             detail::make_row(t, r, cs, controllers_[c]->params().c1, u_[c], evals_[c].state.e3_hat,
                              plant_.input_at(c, t, plant_state(y_), u_)));
      }
      end.delivered(step, t);  // the row is out; the step may still fail
      for (int s = 0; s < config_.substeps; ++s) {
        rk4_step(rhs, t + s * h, h, y_.size(), y_, k_, tmp_);
        if (stage_fault_)
          return end.fault(stage_fault_->t, stage_fault_->channel,
                           plant_.channel_name(stage_fault_->channel), stage_fault_->fault,
                           " at an RK4 stage");
      }
      if (!detail::RunEnd::state_ok(y_, config_.state_bound))
        return end.bad_state(y_, t + T, config_.state_bound);
      ticker.tick(step);
    }
    return end.status();
  }

 private:
  std::span<const double> plant_state(std::span<const double> v) const { return v.subspan(0, nx_); }
  template <class Span>
  Span observer_state(Span v, int c) const {
    return v.subspan(obs_offset_[c], obs_offset_[c + 1] - obs_offset_[c]);
  }

  // Every observer from the first sample (RESO: z(0) = e3_hat(0) - w0 e2(0)).
  void start_observers() {
    const auto r0 = reference_.at(0.0);
    for (int c = 0; c < nc_; ++c) {
      const ChannelSample cs = plant_.sample(c, 0.0, plant_state(y_), u_);
      controllers_[c]->start_observer(
          controllers_[c]->evaluate(r0, {cs.x1, cs.x1_dot, cs.e3}).signals);
      controllers_[c]->get_observer_state(observer_state(std::span<double>(y_), c));
    }
  }

  // The controllers' commands at (t, v), observers set from v. Every channel sees the
  // commands of the previous stage; the new ones apply together.
  void commands(double t, std::span<const double> v) {
    const auto r = reference_.at(t);
    u_prev_stage_ = u_stage_;
    for (int c = 0; c < nc_; ++c) {
      auto* ctl = controllers_[c];
      ctl->set_observer_state(observer_state(v, c));
      const ChannelSample cs = plant_.sample(c, t, plant_state(v), u_prev_stage_);
      evals_[c] = ctl->evaluate(r, {cs.x1, cs.x1_dot, cs.e3});
      u_stage_[c] = evals_[c].fault ? u_prev_stage_[c] : evals_[c].state.u;
      if (evals_[c].fault && !stage_fault_) stage_fault_ = {c, evals_[c].fault, t};
    }
  }

  void derivative(double t, const std::vector<double>& v, std::vector<double>& dv) {
    commands(t, v);
    plant_.derivative(t, plant_state(v), u_stage_, std::span<double>(dv).subspan(0, nx_));
    for (int c = 0; c < nc_; ++c)
      controllers_[c]->observer_rates(evals_[c].signals, u_stage_[c],
                                      observer_state(std::span<double>(dv), c));
  }

  // The first controller fault at an RK4 stage (the step is then void).
  struct StageFault {
    int channel;
    unsigned fault;
    double t;
  };

  Plant& plant_;
  const ReferenceSignal& reference_;
  const std::vector<AnyController*>& controllers_;
  const SimConfig& config_;
  const int nc_;
  const std::size_t nx_;
  std::vector<std::size_t> obs_offset_;
  std::vector<double> y_, k_[4], tmp_;
  std::vector<double> u_, u_stage_, u_prev_stage_;
  std::vector<AnyController::Evaluation> evals_;
  std::optional<StageFault> stage_fault_;
};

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
    return ContinuousLoop(plant, reference, controllers, config).run(sink, progress);
  }
  if (io) io->reset();
  if (controllers.size() == 1 && plant.channels() == 1)
    return controllers[0]->simulate_alone(plant, reference, config, sink, progress, io);
  return detail::sampled_loop(plant, reference, controllers, config, sink, progress, io);
}

}  // namespace adrcsm::sim
