// adrcsm simulator: the sensors, the actuator and the disturbances around any plant.
//
// One layer, the same for every plant model and every channel ([sensor], [actuator] and
// [disturbance] of a scenario; docs/simulation.md says where in the sample each part acts).
// Every part is off by default; with all off the simulator does not build the layer and its
// traces are those of the bare plant, bit for bit. At sample k (t = k T), channel c:
//
//   true output   y = x1 + d_out(t),  y' = x1' + d_out'(t)        (metrics and e1, e2, s)
//   sensor y      y_m = delay_Dy( Q(y + bias_y) + noise_y z0 )       Q: round to the step
//   sensor y'     measured:   delay_Dv( Q(y' + bias_v) + noise_v z1 ), then the filter
//                 difference: (y_m[k] - y_m[k-1]) / T (0 at k = 0), then the filter
//   filter        f[k] = f[k-1] + (1 - exp(-T / tau)) (v[k] - f[k-1]),  f[0] = v[0]
//   actuator      u_a = deadzone( ratelimit( u[k - D] ) )            u[k - D] = 0 for k < D
//                 ratelimit: r[k] = r[k-1] + clamp(v - r[k-1], -R T, R T), r[-1] = 0
//                 deadzone:  0 for |v| <= w, v - w sgn(v) beyond
//   plant input   lag state v_l with tau_a v_l' = u_a - v_l (integrated with the plant, v_l(0) =
//                 0), or u_a without a lag; plus d_in(t) at every RK4 stage
//
// z0, z1: standard normals, one a noisy signal and sample (z0 first), by Boost.Random's
// ziggurat (Marsaglia and Tsang) over channel c's SplitMix64 stream stream_for(seed, c)
// (random.hpp): the same numbers on every platform. A delay of D samples delivers the first
// reading for k < D.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "adrcsm/describe.hpp"
#include "adrcsm/sampled.hpp"
#include "parameters.hpp"
#include "plant.hpp"

namespace adrcsm::sim {

class ExpressionReference;

/// The longest delay of a sensor or the actuator [samples].
inline constexpr double kMaxDelaySamples = 100000.0;

/// [sensor.y]: the measured output.
struct OutputSensorParams {
  double noise = 0.0;           ///< sd of additive Gaussian noise [output units], [0, inf)
  double quantization = 0.0;    ///< step of the reading [output units], (0, inf); 0 = off
  double counts_per_rev = 0.0;  ///< encoder counts a revolution: step 2 pi / counts; 0 = off
  double bias = 0.0;            ///< constant offset [output units], finite
  double delay = 0.0;           ///< [samples], a whole number
};

/// Where the measured rate comes from.
enum class RateSource { kMeasured, kDifference };

/// [sensor.y_dot]: the measured output rate.
struct RateSensorParams {
  RateSource source = RateSource::kMeasured;
  double noise = 0.0;                 ///< sd [output units / s], [0, inf) (measured only)
  double quantization = 0.0;          ///< step [output units / s], (0, inf) (measured only)
  double bias = 0.0;                  ///< [output units / s], finite (measured only)
  double delay = 0.0;                 ///< [samples] (measured only)
  double filter_time_constant = 0.0;  ///< first-order filter [s], (0, inf); 0 = off
};

/// [actuator]: what happens to the controller's command (after its own u_max) on its way
/// to the plant.
struct ActuatorParams {
  double rate_limit = std::numeric_limits<double>::infinity();  ///< |du/dt| bound, (0, inf]
  double time_constant = 0.0;  ///< first-order lag [s], (0, inf); 0 = off
  double dead_zone = 0.0;      ///< half-width w [unit of u], [0, inf)
  double delay = 0.0;          ///< [samples]: u computed at k applied at k + delay
};

/// [disturbance]: expressions in t, pi and the [plant.parameters]; "" = off.
struct DisturbanceParams {
  std::string input;       ///< added to the plant input, at every RK4 stage
  std::string output;      ///< added to the plant output (x1), and its rate to x1'
  std::string output_dot;  ///< the output disturbance's rate; "": a central difference
};

/// The whole layer of a scenario.
struct InstrumentsSpec {
  OutputSensorParams y;
  RateSensorParams y_dot;
  ActuatorParams actuator;
  DisturbanceParams disturbance;
  Parameters parameters;  ///< the plant's, for the disturbance expressions

  /// Whether any part acts at the samples (sensors, the discrete actuator parts, the output
  /// disturbance): the loop then calls Instruments.
  bool samples_anything() const;
  /// Whether the plant must be wrapped (the actuator lag, the input disturbance).
  bool wraps_plant() const;
  /// Whether the actuator's sample-time parts act (delay, rate limit, dead zone).
  bool actuates() const;
  /// Whether the measured y differs from the output (noise, quantisation, bias or delay).
  bool senses_y() const;
  /// The quantisation steps and noise sds the sensors add to y and y' at sample time T (for
  /// adrcsm::noise_layer): a differenced rate's are y's over T (two roundings: step 2 q / T,
  /// whose half is the largest error q / T; sd sqrt(2) sd_y / T); the rate filter, with a = 1 -
  /// exp(-T / tau), passes a step's a and an sd's sqrt(a / (2 - a)) (white noise through f[k] =
  /// f[k-1] + a (v[k] - f[k-1])).
  SensorNoise<double> noise(double sample_time) const;
};

/// The layer's sample-time parts for every channel of one run. Allocates only when built.
class Instruments {
 public:
  /// Throws ExpressionError for a bad output disturbance.
  Instruments(const InstrumentsSpec& spec, int channels, double sample_time, std::uint64_t seed);
  ~Instruments();
  Instruments(const Instruments&) = delete;
  Instruments& operator=(const Instruments&) = delete;

  /// At sample t: adds the output disturbance to cs.x1 and cs.x1_dot (the true output), then
  /// sets cs.y and cs.y_dot to what the sensors report. Called once a sample, in order.
  void measure(int channel, double t, ChannelSample& cs);
  /// The actuator's output over the period that starts now, for the command u.
  double actuate(int channel, double u);
  /// Back to the state before the first sample (a repeated run draws the same noise).
  void reset();

 private:
  struct Channel;
  InstrumentsSpec spec_;
  double T_, y_step_, filter_gain_;
  bool actuating_;  ///< spec_.actuates(), read once a sample
  std::uint64_t seed_;
  std::vector<Channel> channels_;
  std::unique_ptr<ExpressionReference> output_;
};

/// A plant whose input goes through the actuator's first-order lag and gets the input
/// disturbance added (InstrumentsSpec::wraps_plant): its state is the inner plant's, then one
/// lag state a channel.
class ActuatedPlant final : public Plant {
 public:
  /// time_constant 0: no lag. Throws ExpressionError for a bad input disturbance.
  ActuatedPlant(std::unique_ptr<Plant> inner, const InstrumentsSpec& spec);
  ~ActuatedPlant() override;

  int channels() const override { return inner_->channels(); }
  std::string channel_name(int channel) const override { return inner_->channel_name(channel); }
  std::size_t state_size() const override;
  std::vector<double> initial_state() const override;
  void derivative(double t, std::span<const double> x, std::span<const double> u,
                  std::span<double> dx) const override;
  ChannelSample sample(int channel, double t, std::span<const double> x,
                       std::span<const double> u_prev) override;
  double input_at(int channel, double t, std::span<const double> x,
                  std::span<const double> u) const override;
  double nominal_b(int channel) const override { return inner_->nominal_b(channel); }
  /// The inner plant's, and RK4's on the lag (lag_step_limit).
  double max_stable_step() const override;
  /// RK4 on tau v' = -v is stable for h < 2.785 tau: 2.5 tau, a margin kept.
  static double lag_step_limit(double tau) { return 2.5 * tau; }
  void want_disturbance(bool on) override {
    Plant::want_disturbance(on);
    inner_->want_disturbance(on);
  }
  bool knows_e3() const override { return inner_->knows_e3(); }
  void reset() override { inner_->reset(); }
  const Plant& inner() const { return *inner_; }

 private:
  // The plant's inputs at (t, x) for the actuator outputs u, into inputs_.
  std::span<const double> inputs(double t, std::span<const double> x,
                                 std::span<const double> u) const;
  std::unique_ptr<Plant> inner_;
  std::size_t inner_size_;
  double tau_;
  std::unique_ptr<ExpressionReference> input_;
  mutable std::vector<double> inputs_;
};

}  // namespace adrcsm::sim

namespace adrcsm {

template <>
struct Describe<sim::OutputSensorParams> : Names<"y", "sensor.y", "the measured output y"> {
  using P = sim::OutputSensorParams;  ///< the described struct
  static constexpr auto kFields = std::tuple{
      number_field("noise", &P::noise, Domain::kNonNegative, "output units",
                   "standard deviation of additive Gaussian noise, 0 = off; added after the "
                   "quantisation"),
      number_field("quantization", &P::quantization, Domain::kPositive, "output units",
                   "step of the reading, y rounded to a multiple of it; absent = off"),
      number_field("counts_per_rev", &P::counts_per_rev, Domain::kPositive, "counts/rev",
                   "encoder counts a revolution: the step 2 pi / counts (y in rad); absent = off; "
                   "not with quantization"),
      number_field("bias", &P::bias, Domain::kFinite, "output units",
                   "constant offset, added before the quantisation"),
      number_field("delay", &P::delay, Domain::kWholeNumber, "samples",
                   "the reading of k - delay delivered at k (the first reading before), at most "
                   "100000")};
};

template <>
struct Describe<sim::RateSensorParams>
    : Names<"y_dot", "sensor.y_dot", "the measured output rate y'"> {
  using P = sim::RateSensorParams;  ///< the described struct
  static constexpr auto kFields = std::tuple{
      choice_field(
          "source", &P::source,
          {{"measured", sim::RateSource::kMeasured}, {"difference", sim::RateSource::kDifference}},
          "a rate sensor (x1' with the keys below), or the backward difference (y_m[k] - "
          "y_m[k-1]) / T of the measured y, 0 at k = 0"),
      number_field("noise", &P::noise, Domain::kNonNegative, "output units/s",
                   "standard deviation of additive Gaussian noise, 0 = off (source = measured)"),
      number_field("quantization", &P::quantization, Domain::kPositive, "output units/s",
                   "step of the reading; absent = off (source = measured)"),
      number_field("bias", &P::bias, Domain::kFinite, "output units/s",
                   "constant offset (source = measured)"),
      number_field("delay", &P::delay, Domain::kWholeNumber, "samples",
                   "the reading of k - delay delivered at k (source = measured; a difference "
                   "has y's delay), at most 100000"),
      number_field("filter_time_constant", &P::filter_time_constant, Domain::kPositive, "s",
                   "first-order low-pass filter of the rate, f[k] = f[k-1] + (1 - exp(-T / tau)) "
                   "(v[k] - f[k-1]), f[0] = v[0]; absent = off")};
};

template <>
struct Describe<sim::ActuatorParams>
    : Names<"actuator", "actuator", "the controller's command on its way to the plant"> {
  using P = sim::ActuatorParams;  ///< the described struct
  static constexpr auto kFields = std::tuple{
      number_field("rate_limit", &P::rate_limit, Domain::kPositiveOrInf, "unit of u/s",
                   "bound R of |du/dt|: the output moves at most R T a sample, from 0"),
      number_field("time_constant", &P::time_constant, Domain::kPositive, "s",
                   "first-order lag tau_a v' = u_a - v, integrated with the plant from v(0) = 0; "
                   "absent = off"),
      number_field("dead_zone", &P::dead_zone, Domain::kNonNegative, "unit of u",
                   "half-width w: 0 for |v| <= w, v - w sgn(v) beyond; 0 = off"),
      number_field("delay", &P::delay, Domain::kWholeNumber, "samples",
                   "computation delay: the command of k applied over period k + delay (0 "
                   "before), at most 100000")};
};

}  // namespace adrcsm
