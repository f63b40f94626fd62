// adrcsm simulator: the sensor, actuator and disturbance layer (instruments.hpp): its sample-time
// parts (Instruments) and the wrapper that lags and disturbs a plant's input (ActuatedPlant).
#include "instruments.hpp"

#include <algorithm>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "random.hpp"
#include "reference.hpp"

namespace adrcsm::sim {

bool InstrumentsSpec::senses_y() const {
  return y.noise > 0 || y.quantization > 0 || y.counts_per_rev > 0 || y.bias != 0 || y.delay > 0;
}

SensorNoise<double> InstrumentsSpec::noise(double T) const {
  SensorNoise<double> n;
  n.y_step = y.quantization > 0     ? y.quantization
             : y.counts_per_rev > 0 ? 2.0 * std::numbers::pi / y.counts_per_rev
                                    : 0.0;
  n.y_sd = y.noise;
  if (y_dot.source == RateSource::kDifference) {
    // Two roundings of y, each within q / 2: the difference is within q, its "step" 2 q / T.
    n.y_dot_step = 2.0 * n.y_step / T;
    n.y_dot_sd = std::sqrt(2.0) * n.y_sd / T;
  } else {
    n.y_dot_step = y_dot.quantization;
    n.y_dot_sd = y_dot.noise;
  }
  if (y_dot.filter_time_constant > 0) {
    const double a = -std::expm1(-T / y_dot.filter_time_constant);
    n.y_dot_step *= a;
    n.y_dot_sd *= std::sqrt(a / (2.0 - a));
  }
  return n;
}

bool InstrumentsSpec::samples_anything() const {
  const bool y_on = senses_y();
  const bool rate_on = y_dot.source == RateSource::kDifference || y_dot.noise > 0 ||
                       y_dot.quantization > 0 || y_dot.bias != 0 || y_dot.delay > 0 ||
                       y_dot.filter_time_constant > 0;
  return y_on || rate_on || actuates() || !disturbance.output.empty();
}

bool InstrumentsSpec::actuates() const {
  return std::isfinite(actuator.rate_limit) || actuator.dead_zone > 0 || actuator.delay > 0;
}

bool InstrumentsSpec::wraps_plant() const {
  return actuator.time_constant > 0 || !disturbance.input.empty();
}

namespace {

// A delay line of `delay` samples: push(v) returns the value pushed `delay` calls before;
// until then the first value pushed (a sensor's first reading) or 0 (a command not yet
// computed).
class DelayLine {
 public:
  DelayLine(double delay, bool hold_first)
      : buffer_(static_cast<std::size_t>(delay) + 1), hold_first_(hold_first) {}
  double push(double v) {
    if (buffer_.size() == 1) return v;
    if (count_ == 0) std::fill(buffer_.begin(), buffer_.end(), hold_first_ ? v : 0.0);
    buffer_[head_] = v;
    head_ = (head_ + 1) % buffer_.size();
    ++count_;
    return buffer_[head_];  // the oldest entry: written buffer_.size() - 1 pushes ago
  }
  void reset() { head_ = 0, count_ = 0; }

 private:
  std::vector<double> buffer_;
  bool hold_first_;
  std::size_t head_ = 0;
  long count_ = 0;
};

// step * round(v / step), round half away from zero as std::round, inline: libm's round is a
// call of 20 instructions, this is exact for every double. |q| < 2^52: q - trunc(q) is exact;
// beyond, q is an integer already.
double quantise(double v, double step) {
  const double q = v / step;
  if (!(std::abs(q) < 0x1p52)) return step * q;
  double r = static_cast<double>(static_cast<std::int64_t>(q));
  const double frac = q - r;
  if (frac >= 0.5) r += 1.0;
  if (frac <= -0.5) r -= 1.0;
  return step * std::copysign(r, q);  // -0.3 rounds to -0, as std::round does
}

// The disturbance `text` (and its rate, "" for a difference), named `name` in errors.
std::unique_ptr<ExpressionReference> signal(const std::string& text, const std::string& rate,
                                            const Parameters& parameters, const char* name,
                                            const char* rate_name) {
  if (text.empty()) return nullptr;
  return std::make_unique<ExpressionReference>(text, rate, "", parameters,
                                               std::array<const char*, 3>{name, rate_name, name});
}

}  // namespace

// SplitMix64 as a uniform random bit generator (random.hpp: the same numbers everywhere).
struct NoiseEngine {
  using result_type = std::uint64_t;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }
  result_type operator()() noexcept { return bits.next(); }
  SplitMix64 bits{0};
};

struct Instruments::Channel {
  explicit Channel(const InstrumentsSpec& spec)
      : y_delay(spec.y.delay, true),
        rate_delay(spec.y_dot.delay, true),
        u_delay(spec.actuator.delay, false) {}
  DelayLine y_delay, rate_delay, u_delay;
  NoiseEngine engine;
  boost::random::normal_distribution<double> normal;  // Marsaglia and Tsang's ziggurat
  double y_prev = 0.0, filtered = 0.0, rate_limited = 0.0;
  bool first = true;
};

Instruments::Instruments(const InstrumentsSpec& spec, int channels, double sample_time,
                         std::uint64_t seed)
    : spec_(spec),
      T_(sample_time),
      y_step_(spec.y.counts_per_rev > 0 ? 2.0 * std::numbers::pi / spec.y.counts_per_rev
                                        : spec.y.quantization),
      filter_gain_(spec.y_dot.filter_time_constant > 0
                       ? -std::expm1(-sample_time / spec.y_dot.filter_time_constant)
                       : 1.0),
      actuating_(spec.actuates()),
      seed_(seed),
      output_(signal(spec.disturbance.output, spec.disturbance.output_dot, spec.parameters,
                     "output", "output_dot")) {
  channels_.reserve(static_cast<std::size_t>(channels));
  for (int c = 0; c < channels; ++c) channels_.emplace_back(spec_);
  reset();
}

Instruments::~Instruments() = default;

void Instruments::reset() {
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    Channel& ch = channels_[c];
    ch.engine.bits = stream_for(seed_, static_cast<std::uint64_t>(c));
    ch.normal.reset();
    ch.y_delay.reset(), ch.rate_delay.reset(), ch.u_delay.reset();
    ch.y_prev = ch.filtered = ch.rate_limited = 0.0;
    ch.first = true;
  }
}

void Instruments::measure(int channel, double t, ChannelSample& cs) {
  Channel& ch = channels_[static_cast<std::size_t>(channel)];
  if (output_) {
    cs.x1 += output_->value(t);
    cs.x1_dot += output_->rate(t);
  }
  // Each part only where it is on: off, it is skipped, not applied at zero (the identity
  // to the last bit either way; skipping is what keeps the noisy loop cheap).
  const OutputSensorParams& ys = spec_.y;
  double y = cs.x1;
  if (ys.bias != 0) y += ys.bias;
  if (y_step_ > 0) y = quantise(y, y_step_);               // y_step_ > 0: a step is given
  if (ys.noise > 0) y += ys.noise * ch.normal(ch.engine);  // y's normal first, then y_dot's
  if (ys.delay > 0) y = ch.y_delay.push(y);
  const RateSensorParams& vs = spec_.y_dot;
  double rate = cs.x1_dot;
  if (vs.source == RateSource::kDifference) {
    rate = ch.first ? 0.0 : (y - ch.y_prev) / T_;
    ch.y_prev = y;
  } else {
    if (vs.bias != 0) rate += vs.bias;
    if (vs.quantization > 0) rate = quantise(rate, vs.quantization);
    if (vs.noise > 0) rate += vs.noise * ch.normal(ch.engine);
    if (vs.delay > 0) rate = ch.rate_delay.push(rate);
  }
  // Off, the filter must be skipped: f + 1 (v - f) is not always v.
  if (vs.filter_time_constant > 0)
    rate = ch.filtered = ch.first ? rate : ch.filtered + filter_gain_ * (rate - ch.filtered);
  ch.first = false;
  cs.y = y;
  cs.y_dot = rate;
}

double Instruments::actuate(int channel, double u) {
  if (!actuating_) return u;
  Channel& ch = channels_[static_cast<std::size_t>(channel)];
  const ActuatorParams& a = spec_.actuator;
  double v = ch.u_delay.push(u);
  if (std::isfinite(a.rate_limit)) {
    const double step = a.rate_limit * T_;
    ch.rate_limited += std::clamp(v - ch.rate_limited, -step, step);
    v = ch.rate_limited;
  }
  if (a.dead_zone > 0) v = std::abs(v) <= a.dead_zone ? 0.0 : v - std::copysign(a.dead_zone, v);
  return v;
}

// --- ActuatedPlant ------------------------------------------------------------------------

ActuatedPlant::ActuatedPlant(std::unique_ptr<Plant> inner, const InstrumentsSpec& spec)
    : inner_(std::move(inner)),
      inner_size_(inner_->state_size()),
      tau_(spec.actuator.time_constant),
      input_(signal(spec.disturbance.input, "", spec.parameters, "input", "input")),
      inputs_(static_cast<std::size_t>(inner_->channels())) {
  if (state_size() > kMaxState)
    throw std::invalid_argument("actuator lag: the plant's " + std::to_string(inner_size_) +
                                " states and one lag state a channel exceed " +
                                std::to_string(kMaxState));
}

ActuatedPlant::~ActuatedPlant() = default;

std::size_t ActuatedPlant::state_size() const {
  return inner_size_ + (tau_ > 0 ? static_cast<std::size_t>(inner_->channels()) : 0);
}

std::vector<double> ActuatedPlant::initial_state() const {
  std::vector<double> x = inner_->initial_state();
  x.resize(state_size(), 0.0);
  return x;
}

std::span<const double> ActuatedPlant::inputs(double t, std::span<const double> x,
                                              std::span<const double> u) const {
  const double d = input_ ? input_->value(t) : 0.0;
  for (std::size_t c = 0; c < inputs_.size(); ++c)
    inputs_[c] = (tau_ > 0 ? x[inner_size_ + c] : (u.empty() ? 0.0 : u[c])) + d;
  return inputs_;
}

void ActuatedPlant::derivative(double t, std::span<const double> x, std::span<const double> u,
                               std::span<double> dx) const {
  inner_->derivative(t, x.first(inner_size_), inputs(t, x, u), dx.first(inner_size_));
  if (tau_ > 0)
    for (std::size_t c = 0; c < inputs_.size(); ++c)
      dx[inner_size_ + c] = (u[c] - x[inner_size_ + c]) / tau_;
}

ChannelSample ActuatedPlant::sample(int channel, double t, std::span<const double> x,
                                    std::span<const double> u_prev) {
  return inner_->sample(channel, t, x.first(inner_size_), inputs(t, x, u_prev));
}

double ActuatedPlant::input_at(int channel, double t, std::span<const double> x,
                               std::span<const double> u) const {
  return inputs(t, x, u)[static_cast<std::size_t>(channel)];
}

double ActuatedPlant::max_stable_step() const {
  // Classic RK4 on y' = -y / tau is stable for h / tau < 2.785; keep a margin.
  return std::min(inner_->max_stable_step(),
                  tau_ > 0 ? lag_step_limit(tau_) : std::numeric_limits<double>::infinity());
}

}  // namespace adrcsm::sim
