#include "sweep/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "report/writers.hpp"

namespace adrcsm::sweep {

double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  const double h = static_cast<double>(sorted.size() - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

SampleStats sample_stats(std::vector<double>& values) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  SampleStats s{static_cast<long>(values.size()), kNan, kNan, kNan, kNan, kNan, kNan, kNan};
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (const double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  if (values.size() > 1) {
    double squares = 0.0;
    for (const double v : values) squares += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(squares / static_cast<double>(values.size() - 1));
  }
  s.min = values.front();
  s.max = values.back();
  s.p5 = quantile_of_sorted(values, 0.05);
  s.p50 = quantile_of_sorted(values, 0.5);
  s.p95 = quantile_of_sorted(values, 0.95);
  return s;
}

std::vector<std::string> sweep_metrics(const std::vector<std::string>& given) {
  const auto& names = report::metric_names();
  std::vector<bool> chosen(names.size(), false);
  bool any = false;
  for (const std::string& text : given) {
    for (std::size_t start = 0;;) {
      const std::size_t comma = text.find(',', start);
      const std::string name = text.substr(start, comma - start);
      if (name == "all") {
        chosen.assign(names.size(), true);
      } else {
        const auto it = std::find(names.begin(), names.end(), name);
        if (it == names.end()) {
          std::string allowed;
          for (const auto& n : names) allowed += n + ", ";
          throw std::invalid_argument("--metric " + name + ": unknown metric; the metrics are " +
                                      allowed + "or all");
        }
        chosen[static_cast<std::size_t>(it - names.begin())] = true;
      }
      any = true;
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  if (!any)
    for (const char* d : kDefaultSweepMetrics)
      chosen[static_cast<std::size_t>(std::find(names.begin(), names.end(), d) - names.begin())] =
          true;
  std::vector<std::string> out;
  for (std::size_t k = 0; k < names.size(); ++k)
    if (chosen[k]) out.push_back(names[k]);
  return out;
}

std::string metric_unit(const std::string& metric, const scenario::PlotSpec& plot) {
  // A unit of several words is bracketed before a power: (output units)^2.
  const auto power = [](const std::string& unit, const char* exponent) {
    return (unit.find(' ') == std::string::npos ? unit : "(" + unit + ")") + exponent;
  };
  const std::string &out = plot.output_unit, &in = plot.input_unit, &t = plot.time_unit;
  if (metric == "steady_error" || metric == "e_ave" || metric == "e_max") return out;
  if (metric == "settling_time" || metric == "first_entry_time" || metric == "reaching_time")
    return t;
  if (metric == "iau") return in + " " + t;
  if (metric == "tv_u" || metric == "u_max_abs") return in;
  if (metric == "chattering_index") return in + " / " + t;
  if (metric == "reaching_level") return out + " / " + t;  // s = c1 e1 + e1'
  if (metric == "ise") return power(out, "^2") + " " + t;
  if (metric == "itae") return out + " " + power(t, "^2");
  throw std::invalid_argument("no unit for metric " + metric);
}

PointStats::PointStats(std::size_t groups, std::vector<std::string> metrics, long draws)
    : metrics_(std::move(metrics)),
      counts_(groups),
      values_(groups * metrics_.size()),
      stats_(groups * metrics_.size()) {
  for (auto& v : values_) v.reserve(static_cast<std::size_t>(draws));
}

void PointStats::add(std::size_t group, const sim::SimStatus& status, const sim::Metrics& m) {
  GroupCounts& c = counts_[group];
  ++c.runs;
  ++c.reasons[static_cast<std::size_t>(status.reason)];
  if (!status.ok()) return;  // a run that stopped early has metrics of a part of it only
  for (std::size_t k = 0; k < metrics_.size(); ++k) {
    const double v = report::metric_value(m, metrics_[k]);
    if (std::isfinite(v)) {
      values_[group * metrics_.size() + k].push_back(v);
    } else {
      ++stats_[group * metrics_.size() + k].undefined;
    }
  }
}

void PointStats::finish() {
  for (std::size_t k = 0; k < values_.size(); ++k) stats_[k].stats = sample_stats(values_[k]);
}

void PointStats::clear() {
  for (auto& c : counts_) c = {};
  for (auto& v : values_) v.clear();
  for (auto& s : stats_) s = {};
}

}  // namespace adrcsm::sweep
