// adrcsm simulator: tracking and effort metrics, accumulated one sample at a time.
//
// Over the metrics window [window_start, window_end] (default the whole run), with
// samples t_k and sample time T:
//   steady_error      max |e1| over the last `steady_window` seconds of the window
//   convergence_time  the earliest sample time after which |e1| stays <= steady_error
//                     (reading of the paper's "first moment the error enters the
//                     steady-state interval"; literally that is t = 0 for a sine)
//   iau               sum |u_k| T                 (integral of |u|)
//   tv_u              sum |u_{k+1} - u_k|         (total variation: the chattering index)
//   e_ave             mean of e1 (signed)         e_max   max |e1|
//   ise               sum e1^2 T                  itae    sum t_k |e1| T
//   reaching_time     first t_k with |s| <= reaching_tolerance (NaN if never)
// The accumulator keeps O(1) state but for the convergence time, for which it keeps the
// suffix maxima of |e1| (small for a converging or chattering error).
#pragma once

#include <limits>
#include <vector>

namespace adrcsm::sim {

struct MetricsConfig {
  double steady_window = 2.0;                                   ///< [s], (0, inf)
  double window_start = 0.0;                                    ///< [s]
  double window_end = std::numeric_limits<double>::infinity();  ///< [s]
  double reaching_tolerance = 1e-2;  ///< |s| threshold for reaching_time, (0, inf)
};

struct Metrics {
  double steady_error = 0, convergence_time = 0, iau = 0, tv_u = 0, e_ave = 0, e_max = 0, ise = 0,
         itae = 0;
  double reaching_time = std::numeric_limits<double>::quiet_NaN();
  long samples = 0;  ///< samples inside the window
};

/// The metrics' names in output order (metrics.json, sweep.csv, summary.md) and members.
struct MetricColumn {
  const char* name;
  double Metrics::*member;
};
inline constexpr MetricColumn kMetricColumns[] = {{"steady_error", &Metrics::steady_error},
                                                  {"convergence_time", &Metrics::convergence_time},
                                                  {"iau", &Metrics::iau},
                                                  {"tv_u", &Metrics::tv_u},
                                                  {"e_ave", &Metrics::e_ave},
                                                  {"e_max", &Metrics::e_max},
                                                  {"ise", &Metrics::ise},
                                                  {"itae", &Metrics::itae},
                                                  {"reaching_time", &Metrics::reaching_time}};
static_assert(sizeof(kMetricColumns) / sizeof(kMetricColumns[0]) * sizeof(double) + sizeof(long) ==
                  sizeof(Metrics),
              "every double member of Metrics is a metric column");

class MetricsAccumulator {
 public:
  /// end_time: the time of the run's last sample (the steady window ends there, or at
  /// window_end if that is earlier).
  MetricsAccumulator(const MetricsConfig& config, double sample_time, double end_time);
  void add(double t, double e1, double s, double u);
  Metrics finish() const;

 private:
  MetricsConfig c_;
  double T_;
  double steady_from_;
  Metrics m_;
  double sum_e1_ = 0.0;
  double last_u_ = 0.0;
  bool any_ = false;
  double steady_max_ = 0.0;
  double first_t_ = 0.0;
  struct Peak {
    double t, abs_e1;
  };
  std::vector<Peak> suffix_max_;  ///< strictly decreasing |e1| with increasing t
};

}  // namespace adrcsm::sim
