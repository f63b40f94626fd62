// adrcsm sweep: the statistics of a sweep's runs, per grid point, controller and metric.
//
// A sweep's runs arrive in index order (run_each), and the draws of one grid point are
// consecutive runs. PointStats keeps, for the grid point being run, the values of each
// (controller, channel) group and metric: draws x groups x metrics doubles, reserved once
// and reused for every point, so the memory does not grow with the number of grid points,
// and the statistics of a point are the same whatever the number of threads or ranks (the
// values arrive in the same order).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "sim/metrics.hpp"
#include "sim/run_types.hpp"

namespace adrcsm::sweep {

/// The q-quantile (q in [0, 1]) of `sorted` (ascending, finite, not empty) by linear
/// interpolation between order statistics: with h = (n - 1) q, x[floor h] + (h - floor h)
/// (x[floor h + 1] - x[floor h]) (Hyndman and Fan's type 7, numpy's and R's default).
double quantile_of_sorted(const std::vector<double>& sorted, double q);

/// The statistics of a sample of finite values. mean, min, the quantiles and max are NaN
/// when n = 0; sd (the sample standard deviation, divisor n - 1) when n < 2.
struct SampleStats {
  long n = 0;
  double mean, sd, min, p5, p50, p95, max;
};

/// Sorts `values` (finite) in place and returns their statistics. The mean and the
/// standard deviation are two passes in the sorted order.
SampleStats sample_stats(std::vector<double>& values);

/// The metrics a sweep shows: every --metric value, each a name or a comma-separated list
/// of names, or "all"; none given: kDefaultSweepMetrics. Duplicates are kept once, in
/// metric_names() order. Throws std::invalid_argument "--metric NAME: unknown metric; the
/// metrics are steady_error, ..., reaching_time, or all".
std::vector<std::string> sweep_metrics(const std::vector<std::string>& given);
inline constexpr const char* kDefaultSweepMetrics[] = {"steady_error", "settling_time",
                                                       "chattering_index"};

/// The unit of a metric in the scenario's [plot] words, e.g. "rad" for steady_error, "s"
/// for settling_time, "N m / s" for chattering_index (input unit per time unit).
std::string metric_unit(const std::string& metric, const scenario::PlotSpec& plot);

/// The statistics of one metric of one group at one grid point.
struct MetricStats {
  SampleStats stats;
  long undefined = 0;  ///< completed runs whose metric is not defined (null)
};

/// One (controller, channel) group at one grid point, or over the whole sweep (runs and
/// reasons only).
struct GroupCounts {
  long runs = 0;
  /// Runs by how they ended, indexed by sim::StopReason; runs - reasons[kCompleted] did not
  /// complete.
  std::array<long, 5> reasons{};
  long not_completed() const { return runs - reasons[0]; }
};

class PointStats {
 public:
  /// groups: the (controller, channel) groups of every run, in result order; metrics: the
  /// names whose values are kept; draws: the runs of one grid point.
  PointStats(std::size_t groups, std::vector<std::string> metrics, long draws);

  /// One group's result of one run of the current point.
  void add(std::size_t group, const sim::SimStatus& status, const sim::Metrics& metrics);
  /// Computes the point's statistics (values[group][metric] then holds the sorted values).
  void finish();
  /// Forgets the point (keeping the memory) for the next one.
  void clear();

  const std::vector<std::string>& metrics() const { return metrics_; }
  const GroupCounts& counts(std::size_t group) const { return counts_[group]; }
  const MetricStats& stats(std::size_t group, std::size_t metric) const {
    return stats_[group * metrics_.size() + metric];
  }
  /// The sorted defined values of a completed point (after finish()).
  const std::vector<double>& values(std::size_t group, std::size_t metric) const {
    return values_[group * metrics_.size() + metric];
  }

 private:
  std::vector<std::string> metrics_;
  std::vector<GroupCounts> counts_;
  std::vector<std::vector<double>> values_;  // [group * metrics + metric]
  std::vector<MetricStats> stats_;
};

}  // namespace adrcsm::sweep
