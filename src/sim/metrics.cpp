#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace adrcsm::sim {

MetricsAccumulator::MetricsAccumulator(const MetricsConfig& config, double sample_time,
                                       double end_time)
    : c_(config), T_(sample_time) {
  const double end = std::min(end_time, c_.window_end);
  // Half a sample of slack so that a window boundary on a sample instant includes it.
  steady_from_ = end - c_.steady_window - 0.5 * T_;
}

void MetricsAccumulator::add(double t, double e1, double s, double u) {
  if (t < c_.window_start - 0.5 * T_ || t > c_.window_end + 0.5 * T_) return;
  const double a = std::abs(e1);
  if (!any_) first_t_ = t;
  ++m_.samples;
  sum_e1_ += e1;
  m_.e_max = std::max(m_.e_max, a);
  m_.iau += std::abs(u) * T_;
  if (any_) m_.tv_u += std::abs(u - last_u_);
  m_.ise += e1 * e1 * T_;
  m_.itae += t * a * T_;
  if (std::isnan(m_.reaching_time) && std::abs(s) <= c_.reaching_tolerance) m_.reaching_time = t;
  if (t >= steady_from_) steady_max_ = std::max(steady_max_, a);
  while (!suffix_max_.empty() && suffix_max_.back().abs_e1 <= a) suffix_max_.pop_back();
  suffix_max_.push_back({t, a});
  last_u_ = u;
  any_ = true;
}

Metrics MetricsAccumulator::finish() const {
  Metrics m = m_;
  if (m.samples == 0) {
    // No sample in the window: nothing is defined.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    m.steady_error = m.convergence_time = m.iau = m.tv_u = m.e_ave = m.e_max = m.ise = m.itae =
        m.reaching_time = nan;
    return m;
  }
  m.e_ave = sum_e1_ / static_cast<double>(m.samples);
  m.steady_error = steady_max_;
  // The last sample with |e1| > steady_error is the last suffix maximum above it; the
  // error stays within from the next sample on.
  m.convergence_time = first_t_;
  for (auto it = suffix_max_.rbegin(); it != suffix_max_.rend(); ++it) {
    if (it->abs_e1 > m.steady_error) {
      m.convergence_time = it->t + T_;
      break;
    }
  }
  return m;
}

}  // namespace adrcsm::sim
