// adrcsm simulator: a controller of any law and observer behind one interface.
//
// The core is compile-time composed (SlidingModeController<Law, Obs>); scenario files
// choose at run time. This is the one place where the two meet.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <variant>

#include "adrcsm/adrcsm.hpp"
#include "plant.hpp"
#include "reference.hpp"
#include "run_types.hpp"

namespace adrcsm::sim {

/// The law (observer) whose Params a config's alternative is: LawFor<BrlParams<double>> is
/// Brl<double>.
template <class Config>
using LawFor = typename WithParams<std::decay_t<Config>, AllLaws<double>>::type;
template <class Config>
using ObserverFor = typename WithParams<std::decay_t<Config>, AllObservers<double>>::type;

/// A law's or an observer's parameters; the alternative says which one.
using LawConfig = ParamsVariant<AllLaws<double>>::type;
using ObserverConfig = ParamsVariant<AllObservers<double>>::type;

/// The key of the law or observer a config holds, as scenario files write it ("brl").
template <class... Ps>
const char* config_key(const std::variant<Ps...>& config) {
  return std::visit([](const auto& p) { return Describe<std::decay_t<decltype(p)>>::kKey; },
                    config);
}

/// What an observer's e3_hat is, as figures name it: "e3_hat = 0 (no observer)", "e3_hat, the
/// model's e3" or "e3_hat, RESO's estimate"; with_gain_gap: it estimates e3 + (b0 - b) u (an
/// observer of the measurements) rather than reading the model's e3 or giving 0.
struct EstimateWords {
  std::string text;
  bool with_gain_gap;
};
EstimateWords estimate_words(const ObserverConfig& observer);

/// Whether the observer reads the plant model's e3 (kReadsModelE3: "model"), so that the
/// plant must know it (Plant::knows_e3()).
bool observer_reads_model_e3(const ObserverConfig& observer);

/// Whether the observer estimates the rate from y (kEstimatesRate: LESO) and so never reads
/// the measured y'.
bool observer_estimates_rate(const ObserverConfig& observer);

/// The observer's max_stable_step(): the largest sample period its step is stable at
/// (+inf for the exact ZOH steps and stateless observers).
double observer_max_stable_step(const ObserverConfig& observer);

/// The law's condition on the sample time T (adrcsm::sample_time_condition), none where it
/// states none.
SampleTimeCondition<double> law_sample_time_condition(const LawConfig& law, double T);

/// The law's note on its Euler map's cycle (adrcsm::euler_cycle_note), none where it has
/// none.
EulerCycleNote<double> law_euler_cycle_note(const LawConfig& law, double T, double d);

/// s' = law(s) of a configured law.
std::function<double(double)> law_function(const LawConfig& law);
/// The law's closed-form reaching time from s0.
ReachingTime<double> reaching_time(const LawConfig& law, double s0);

class AnyController {
 public:
  struct Evaluation {
    ObserverSignals<double> signals;
    ControllerState<double> state;
    unsigned fault;
  };

  /// What one sampled update produced, in one call.
  struct Update {
    double u;
    double e3_hat;
    unsigned faults;
  };

  virtual ~AnyController() = default;
  virtual double update(const Reference<double>& r, const Measurement<double>& m, double dt) = 0;
  /// update() and the state it leaves in one call (implementations make it one virtual
  /// call; this default composes the three).
  virtual Update update_sample(const Reference<double>& r, const Measurement<double>& m,
                               double dt) {
    const double u = update(r, m, dt);
    return {u, state().e3_hat, faults()};
  }
  virtual const ControllerState<double>& state() const = 0;
  virtual const ControllerParams<double>& params() const = 0;
  virtual unsigned faults() const = 0;
  virtual void reset() = 0;
  /// s' that the law asks for at s.
  virtual double law(double s) const = 0;
  virtual bool needs_rate() const = 0;      ///< false for output-only observers (LESO)
  virtual bool reads_model_e3() const = 0;  ///< true for the "model" observer

  // Continuous-time use: the observer's state vector and dynamics.
  virtual std::size_t observer_states() const = 0;
  virtual void get_observer_state(std::span<double> out) const = 0;
  virtual void set_observer_state(std::span<const double> in) = 0;
  /// Sets the observer's initial state from the first sample (RESO, LESO).
  virtual void start_observer(const ObserverSignals<double>& sig) = 0;
  virtual void observer_rates(const ObserverSignals<double>& sig, double u,
                              std::span<double> out) const = 0;
  virtual Evaluation evaluate(const Reference<double>& r, const Measurement<double>& m) = 0;

  /// simulate() in mode kSampled with this controller alone on a single-channel plant.
  /// make_controller's controllers run the loop compiled for their law and observer and
  /// for the plant's type in PlantRef (no virtual call in it but the reference and the
  /// sink); this default runs it through this interface. io as for simulate().
  virtual SimStatus simulate_alone(Plant& plant, const ReferenceSignal& reference,
                                   const SimConfig& config, const TraceSink& sink,
                                   const Progress& progress, Instruments* io);
};

/// The band of the law's one-step map over the held sample `held` (its dt, c1 and e2(0);
/// c1 = 0: the Euler map) from s0 with the constant disturbance d (adrcsm/band.hpp), in the
/// sampled form `sampled` (the cap, its kappa, or the implicit step).
SampledBand<double> sampled_band(const LawConfig& law, const SampledParams<double>& sampled,
                                 const HeldSample<double>& held, double d, double s0,
                                 const BandOptions& options = {});

/// `sampled` wraps the law in SampledSafe (adrcsm/sampled.hpp): the cap (safe, kappa) or the
/// implicit step keeps one sample from carrying s across the surface in the loop's model;
/// SampledParams{} runs the law as it is. Throws std::invalid_argument (with the core's
/// message) on a bad parameter.
std::unique_ptr<AnyController> make_controller(const ControllerParams<double>& params,
                                               const LawConfig& law, const ObserverConfig& observer,
                                               const SampledParams<double>& sampled = {});

}  // namespace adrcsm::sim
