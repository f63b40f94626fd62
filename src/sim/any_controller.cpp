#include "any_controller.hpp"

#include "loop.hpp"
#include "paper_plants.hpp"

namespace adrcsm::sim {
namespace {

template <class Law, class Obs>
class Model final : public AnyController {
 public:
  Model(const ControllerParams<double>& p, const Law& law, const Obs& obs,
        const SampledParams<double>& sampled)
      : ctl_(p, SampledSafe<Law>(law, sampled), obs) {}
  double update(const Reference<double>& r, const Measurement<double>& m, double dt) override {
    return ctl_.update(r, m, dt);
  }
  Update update_sample(const Reference<double>& r, const Measurement<double>& m,
                       double dt) override {
    const double u = ctl_.update(r, m, dt);
    return {u, ctl_.state().e3_hat, ctl_.faults()};
  }
  const ControllerState<double>& state() const override { return ctl_.state(); }
  const ControllerParams<double>& params() const override { return ctl_.params(); }
  unsigned faults() const override { return ctl_.faults(); }
  void reset() override { ctl_.reset(); }
  double law(double s) const override { return ctl_.law()(s); }
  bool needs_rate() const override { return !Obs::kEstimatesRate; }
  bool reads_model_e3() const override { return Obs::kReadsModelE3; }

  std::size_t observer_states() const override { return Obs::kStates; }
  void get_observer_state(std::span<double> out) const override {
    const auto x = ctl_.observer().state();
    for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i];
  }
  void set_observer_state(std::span<const double> in) override {
    typename Obs::State x{};
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = in[i];
    ctl_.observer().set_state(x);
  }
  void start_observer(const ObserverSignals<double>& sig) override { ctl_.observer().start(sig); }
  void observer_rates(const ObserverSignals<double>& sig, double u,
                      std::span<double> out) const override {
    const auto d = ctl_.observer().rates(sig, u);
    for (std::size_t i = 0; i < d.size(); ++i) out[i] = d[i];
  }
  Evaluation evaluate(const Reference<double>& r, const Measurement<double>& m) override {
    const auto ev = ctl_.evaluate(r, m);
    return {ev.signals, ev.state, ev.fault};
  }
  SimStatus simulate_alone(Plant& plant, const ReferenceSignal& reference, const SimConfig& config,
                           const TraceSink& sink, const Progress& progress,
                           Instruments* io) override {
    return std::visit(
        [&](auto* p) {
          return detail::sampled_loop(*p, reference, detail::OneController<Model>{this}, config,
                                      sink, progress, io);
        },
        plant.ref());
  }

 private:
  SlidingModeController<SampledSafe<Law>, Obs> ctl_;
};

}  // namespace

SimStatus AnyController::simulate_alone(Plant& plant, const ReferenceSignal& reference,
                                        const SimConfig& config, const TraceSink& sink,
                                        const Progress& progress, Instruments* io) {
  return detail::sampled_loop(plant, reference, detail::OneController<AnyController>{this}, config,
                              sink, progress, io);
}

std::function<double(double)> law_function(const LawConfig& law) {
  return std::visit(
      [](const auto& p) -> std::function<double(double)> {
        return [l = LawFor<decltype(p)>(p)](double s) { return l(s); };
      },
      law);
}

EstimateWords estimate_words(const ObserverConfig& observer) {
  return std::visit(
      [](const auto& p) -> EstimateWords {
        using Obs = ObserverFor<decltype(p)>;
        if constexpr (Obs::kStates == 0 && !Obs::kReadsModelE3)
          return {"e3_hat = 0 (no observer)", false};
        else if constexpr (Obs::kReadsModelE3 && Obs::kStates == 0)
          return {"e3_hat, the model's e3", false};
        else if constexpr (Obs::kReadsModelE3)
          return {std::string("e3_hat, ") + Describe<std::decay_t<decltype(p)>>::kOwner +
                      "'s estimate from the model's e3",
                  false};
        else
          return {
              std::string("e3_hat, ") + Describe<std::decay_t<decltype(p)>>::kOwner + "'s estimate",
              true};
      },
      observer);
}

bool observer_reads_model_e3(const ObserverConfig& observer) {
  return std::visit([](const auto& p) { return ObserverFor<decltype(p)>::kReadsModelE3; },
                    observer);
}

bool observer_estimates_rate(const ObserverConfig& observer) {
  return std::visit([](const auto& p) { return ObserverFor<decltype(p)>::kEstimatesRate; },
                    observer);
}

double observer_max_stable_step(const ObserverConfig& observer) {
  return std::visit([](const auto& p) { return ObserverFor<decltype(p)>(p).max_stable_step(); },
                    observer);
}

SampleTimeCondition<double> law_sample_time_condition(const LawConfig& law, double T) {
  return std::visit([T](const auto& p) { return sample_time_condition(LawFor<decltype(p)>(p), T); },
                    law);
}

EulerCycleNote<double> law_euler_cycle_note(const LawConfig& law, double T, double d) {
  return std::visit(
      [T, d](const auto& p) { return euler_cycle_note(LawFor<decltype(p)>(p), T, d); }, law);
}

ReachingTime<double> reaching_time(const LawConfig& law, double s0) {
  return std::visit([s0](const auto& p) { return LawFor<decltype(p)>(p).reaching_time(s0); }, law);
}

SampledBand<double> sampled_band(const LawConfig& law, const SampledParams<double>& sampled,
                                 const HeldSample<double>& held, double d, double s0,
                                 const BandOptions& options) {
  return std::visit(
      [&](const auto& p) {
        using Law = LawFor<decltype(p)>;
        if (sampled.active())
          return analyse_band(SampledSafe<Law>(Law(p), sampled), held, d, s0, options);
        return analyse_band(Law(p), held, d, s0, options);
      },
      law);
}

std::unique_ptr<AnyController> make_controller(const ControllerParams<double>& params,
                                               const LawConfig& law, const ObserverConfig& observer,
                                               const SampledParams<double>& sampled) {
  return std::visit(
      [&](const auto& lp, const auto& oc) -> std::unique_ptr<AnyController> {
        using Law = LawFor<decltype(lp)>;
        using Obs = ObserverFor<decltype(oc)>;
        return std::make_unique<Model<Law, Obs>>(params, Law(lp), Obs(oc), sampled);
      },
      law, observer);
}

}  // namespace adrcsm::sim
