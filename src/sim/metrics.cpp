#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace adrcsm::sim {

double reference_peak_to_peak(const ReferenceConfig& config, const ReferenceSignal& signal,
                              long samples, double sample_time) {
  if (const auto* step = std::get_if<StepParams>(&config)) return std::abs(step->value);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (long k = 0; k < samples; ++k) {
    const double xd = signal.at(static_cast<double>(k) * sample_time).xd;
    if (!std::isfinite(xd)) continue;
    lo = std::min(lo, xd);
    hi = std::max(hi, xd);
  }
  return hi >= lo ? hi - lo : 0.0;
}

double metrics_band(const MetricsConfig& config, double reference_peak_to_peak) {
  return std::isnan(config.band) ? config.band_relative * reference_peak_to_peak : config.band;
}

MetricsAccumulator::MetricsAccumulator(const MetricsConfig& config, double sample_time,
                                       double end_time, double band)
    : c_(config), T_(sample_time), band_(band) {
  const double end = std::min(end_time, c_.window_end);
  // Half a sample of slack so that a window boundary on a sample instant includes it.
  steady_from_ = end - c_.steady_window - 0.5 * T_;
}

namespace {
// Where |e1| crosses the band on the segment from (t0, a0) to (t1, a1), a0 and a1 on
// either side of it.
double crossing(double t0, double a0, double t1, double a1, double band) {
  return t0 + (t1 - t0) * (a0 - band) / (a0 - a1);
}
}  // namespace

void MetricsAccumulator::add(double t, double e1, double s, double u) {
  if (t < c_.window_start - 0.5 * T_ || t > c_.window_end + 0.5 * T_) return;
  const double a = std::abs(e1);
  if (!any_) first_t_ = t;
  ++m_.samples;
  sum_e1_ += e1;
  m_.e_max = std::max(m_.e_max, a);
  m_.iau += std::abs(u) * T_;
  m_.u_max_abs = std::max(m_.u_max_abs, std::abs(u));
  if (any_) m_.tv_u += std::abs(u - last_u_);
  m_.ise += e1 * e1 * T_;
  m_.itae += t * a * T_;
  add_reaching(t, std::isfinite(s) ? s : std::numeric_limits<double>::infinity());
  if (t >= steady_from_) steady_max_ = std::max(steady_max_, a);
  const bool inside = a <= band_;
  if (inside) {
    const double at = outside_ ? crossing(prev_t_, prev_abs_e1_, t, a, band_) : t;
    if (!entered_) m_.first_entry_time = at, entered_ = true;
    if (outside_) settled_at_ = at;
  } else {
    ever_outside_ = true;
  }
  outside_ = !inside;
  prev_t_ = t;
  prev_abs_e1_ = a;
  last_t_ = t;
  last_u_ = u;
  any_ = true;
}

Metrics MetricsAccumulator::finish() const {
  Metrics m = m_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (m.samples == 0) {
    // No sample in the window: nothing is defined.
    for (const auto& c : kMetricColumns) m.*(c.member) = nan;
    return m;
  }
  m.e_ave = sum_e1_ / static_cast<double>(m.samples);
  m.steady_error = steady_max_;
  if (!entered_) m.first_entry_time = nan;
  m.settling_time = outside_ ? nan : ever_outside_ ? settled_at_ : first_t_;
  m.chattering_index = last_t_ > first_t_ ? m.tv_u / (last_t_ - first_t_) : nan;
  m.reaching_level = std::max(c_.reaching_tolerance, kReachingBandFactor * steady_max_s_);
  // A steady window from the window's first sample on makes a level above the tolerance
  // hold every sample: no reaching is measured then.
  const bool level_of_everything =
      steady_from_ <= first_t_ && m.reaching_level > c_.reaching_tolerance;
  m.reaching_time = level_of_everything ? nan : reaching_time(m.reaching_level);
  return m;
}

void MetricsAccumulator::add_reaching(double t, double s) {
  const double a = std::abs(s);
  if (t >= steady_from_) steady_max_s_ = std::max(steady_max_s_, a);
  last_abs_s_ = a;
  const double s0 = prev_s_;
  prev_s_ = s;
  if (nearest_ <= c_.reaching_tolerance) return;  // within every level already
  // The first sample is a segment of no length; then the one from the previous sample,
  // which crosses 0 where both ends are finite and of opposite signs.
  const bool crosses = std::isfinite(s0) && std::isfinite(s) && (s0 < 0.0) != (s < 0.0);
  const double nearest = !any_ ? a : crosses ? 0.0 : std::min(std::abs(s0), a);
  if (!(nearest < nearest_)) return;
  nearest_ = nearest;
  if (n_records_ > 0 && records_[n_records_ - 1].count < stride_) {
    // Into the newest block: its stretch now ends with this segment.
    Record& r = records_[n_records_ - 1];
    r.stretch_t1 = t;
    r.stretch_nearest = nearest;
    ++r.count;
    return;
  }
  if (n_records_ == kMaxReachingRecords) {
    // Merge the blocks two by two: every block then holds 2 stride_ segments.
    for (std::size_t i = 0; i < n_records_ / 2; ++i) {
      Record r = records_[2 * i];
      const Record& next = records_[2 * i + 1];
      r.stretch_t1 = next.count > 1 ? next.stretch_t1 : next.t1;
      r.stretch_nearest = next.count > 1 ? next.stretch_nearest : next.nearest;
      r.count += next.count;
      records_[i] = r;
    }
    n_records_ /= 2;
    stride_ *= 2;
  }
  records_[n_records_++] = any_ ? Record{prev_t_, s0, t, s, nearest, t, nearest, 1}
                                : Record{t, s, t, s, nearest, t, nearest, 1};
}

double MetricsAccumulator::reaching_time(double level) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(level) || last_abs_s_ > level) return nan;
  // The blocks' least |s| falls from the oldest to the newest: the first block reaching the
  // level holds the first segment within it.
  const auto begin = records_.begin(), end = begin + static_cast<std::ptrdiff_t>(n_records_);
  const auto within = std::partition_point(
      begin, end, [level](const Record& r) { return r.stretch_nearest > level; });
  if (within == end) return nan;  // not reached: the last sample is above the level
  const Record& r = *within;
  if (r.nearest > level) {
    // Within the level in the block's stretch after its first segment, whose segments were
    // left out: where a straight line from the first segment's end to the stretch's end
    // reaches the level.
    const double a1 = std::abs(r.s1);
    if (!std::isfinite(a1)) return r.stretch_t1;
    return r.t1 +
           (r.stretch_t1 - r.t1) * std::clamp((a1 - level) / (a1 - r.stretch_nearest), 0.0, 1.0);
  }
  const double a0 = std::abs(r.s0);
  if (a0 <= level) return r.t0;  // the first sample
  // On the segment: where the straight line from s0 to s1 reaches |s| = level (at its end
  // if it starts from an infinite s).
  if (!std::isfinite(a0)) return r.t1;
  return r.t0 + (r.t1 - r.t0) * std::clamp((a0 - level) / std::abs(r.s0 - r.s1), 0.0, 1.0);
}

}  // namespace adrcsm::sim
