// adrcsm simulator: plants.
//
// A plant has one or more controlled channels, each in the form of the paper's section 1
// (x1' = x2 + g, x2' = h + b u with y = x1). The simulator integrates its state, samples
// each channel's sensors at the controller's instants and applies one command a channel.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace adrcsm::sim {

class Plant;
class Instruments;
class PaperPlant;
class ExpressionPlant;
/// A plant as its most derived type where the simulator has a loop compiled for it, as
/// Plant* otherwise (every plant runs; the listed ones run with sample() and step() inlined).
using PlantRef = std::variant<Plant*, PaperPlant*, ExpressionPlant*>;

/// What a channel's sensors report at one sample, and what only the simulator knows.
struct ChannelSample {
  double y = 0.0;       ///< measured output (the sensors' reading; x1 without sensors)
  double y_dot = 0.0;   ///< measured output rate (x1' = x2 + g without sensors)
  double x1 = 0.0;      ///< true output (x1, plus the output disturbance, if any)
  double x1_dot = 0.0;  ///< true output rate
  double x2 = 0.0;      ///< true second state
  /// True lumped disturbance e3 = -(g' + h) of this channel where the plant knows it,
  /// NaN otherwise. The "model" observer reads it.
  double e3 = std::numeric_limits<double>::quiet_NaN();
};

class Plant {
 public:
  virtual ~Plant() = default;

  /// Number of controlled channels: 1 for the paper's plants, 2 for the joint pair.
  virtual int channels() const = 0;
  /// Channel names used in file names and reports ("" for a single channel).
  virtual std::string channel_name(int channel) const = 0;
  /// Length of the state vector the simulator integrates.
  virtual std::size_t state_size() const = 0;
  virtual std::vector<double> initial_state() const = 0;

  /// dx = f(t, x, u), u holding one command per channel (after the plant's own limits).
  virtual void derivative(double t, std::span<const double> x, std::span<const double> u,
                          std::span<double> dx) const = 0;

  /// The sensors of one channel at sample time t. u_prev is the command held over the
  /// period that ends at t (zero at t = 0); plants whose e3 depends on u use it. Not
  /// const: noise generators advance.
  virtual ChannelSample sample(int channel, double t, std::span<const double> x,
                               std::span<const double> u_prev) = 0;

  /// What channel's plant input is at (t, x) while the actuator puts out u (the trace's
  /// u_applied): u itself, unless a wrapper (ActuatedPlant) lags it or adds a disturbance.
  virtual double input_at(int channel, double /*t*/, std::span<const double> /*x*/,
                          std::span<const double> u) const {
    return u[static_cast<std::size_t>(channel)];
  }

  /// The input gain b of channel's x2' = h + b u that a controller assumes when its
  /// scenario gives no b0 (the joint pair: 1 / M_cc(0)).
  virtual double nominal_b(int channel) const = 0;
  /// Largest RK4 step that is stable on this plant; +inf where no limit is known.
  virtual double max_stable_step() const { return std::numeric_limits<double>::infinity(); }
  /// Whether step() is the exact map of an input held over the step (a linear plant with
  /// integration = "exact"), which an input that varies within the step would break.
  virtual bool exact_for_held_input() const { return false; }
  /// Whether sample() can report the true e3 (the "model" observer needs it).
  virtual bool knows_e3() const { return true; }

  /// Back to the initial state of any internal generator (noise), for a repeated run.
  virtual void reset() {}

  /// One classic RK4 step of length h with u held: x <- x + h/6 (k1 + 2 k2 + 2 k3 + k4).
  /// Plants override it with a fixed-size step; this one serves any state up to kMaxState.
  virtual void step(double t, double h, std::span<double> x, std::span<const double> u) const;

  /// This plant as its most derived type in PlantRef (TwoStatePlantOf<P> gives P* when P
  /// is listed there).
  virtual PlantRef ref() { return this; }

  /// Whether sample() must compute the true e3. Off, a plant may return NaN and skip its
  /// cost; the simulator turns it on when the trace records e3 or an observer reads it.
  virtual void want_disturbance(bool on) { want_e3_ = on; }
  bool disturbance_wanted() const { return want_e3_; }

  static constexpr std::size_t kMaxState = 16;

 private:
  bool want_e3_ = true;
};

}  // namespace adrcsm::sim
