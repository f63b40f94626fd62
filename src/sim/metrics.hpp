// adrcsm simulator: tracking and effort metrics, accumulated one sample at a time.
//
// Over the metrics window [window_start, window_end] (default the whole run), with
// samples t_k and sample time T, and the band B (MetricsConfig::band, or band_relative
// times the reference's peak-to-peak: metrics_band()):
//   steady_error      max |e1| over the last `steady_window` seconds of the window
//   settling_time     the last time |e1| is outside the band: where |e1| crosses B between
//                     the last sample with |e1| > B and the next one (linear interpolation
//                     of |e1|); the window's first sample if |e1| <= B throughout, NaN if
//                     the last sample is outside (not settled)
//   first_entry_time  the first time |e1| is inside the band: where |e1| crosses B between
//                     the last sample outside and the first with |e1| <= B (interpolated
//                     likewise); the first sample if it is inside, NaN if none is
//   iau               sum |u_k| T                 (integral of |u|)
//   tv_u              sum |u_{k+1} - u_k|         (total variation of u)
//   chattering_index  tv_u / (t_last - t_first)   (total variation per second)
//   u_max_abs         max |u_k|
//   e_ave             mean of e1 (signed)         e_max   max |e1|
//   ise               sum e1^2 T                  itae    sum t_k |e1| T
//   reaching_level    L = max(reaching_tolerance, 2 A), A the max |s| over the steady window:
//                     the tolerance, or twice the band s settles into where that is larger
//   reaching_time     the first time s, its samples joined by straight lines, is within L
//                     (a change of sign crosses 0, so it counts); the window's first sample
//                     if it is within L; NaN if the last sample is above L (a run stopped
//                     before its steady window), if L is not finite, and if L is above the
//                     tolerance while the steady window starts at the window's first
//                     sample (every sample is then within L by construction)
// A gain's small change moves reaching_time a little (away from the rare gains where a
// local minimum of |s| touches L, as for any first-passage time) where the first sample
// within a fixed tolerance jumps: a law whose band is about
// the tolerance has a sample in it, or not, by the luck of one sample, and a band offset
// from 0 that grows past the tolerance took the time away.
// The accumulator's state is bounded: reaching_time keeps the segments between samples
// that came nearer to 0 than every earlier one, until one is within the tolerance (the
// approach: one a sample while |s| falls towards the tolerance), in kMaxReachingRecords
// entries; past that an entry holds a block of 2, 4, ... consecutive ones, the first in
// full, and a crossing inside a block's rest is interpolated across it (exact to within the
// block's time).
// Nothing else it holds grows with the number of samples.
#pragma once

#include <array>
#include <cstddef>
#include <limits>

#include "reference.hpp"

namespace adrcsm::sim {

struct MetricsConfig {
  double steady_window = 2.0;                                   ///< [s], (0, inf)
  double window_start = 0.0;                                    ///< [s]
  double window_end = std::numeric_limits<double>::infinity();  ///< [s]
  double reaching_tolerance = 1e-2;  ///< the least reaching_level [|s| units], (0, inf)
  /// The band of settling_time and first_entry_time [output units], (0, inf); NaN: use
  /// band_relative.
  double band = std::numeric_limits<double>::quiet_NaN();
  /// The band as a fraction of the reference's peak-to-peak over the run, (0, inf); used
  /// when band is NaN.
  double band_relative = 0.02;
};

/// The peak-to-peak of the reference over a run of `samples` samples t_k = k T: for a step
/// its height |value| (from the 0 before the step); otherwise max - min of xd(t_k) over
/// the samples, by one evaluation per sample before the run (the reference is a known
/// function of t alone; O(1) memory). Non-finite values of xd are left out.
double reference_peak_to_peak(const ReferenceConfig& config, const ReferenceSignal& signal,
                              long samples, double sample_time);

/// The absolute band: config.band if set, else band_relative * reference_peak_to_peak.
double metrics_band(const MetricsConfig& config, double reference_peak_to_peak);

struct Metrics {
  double steady_error = 0, settling_time = 0, first_entry_time = 0, iau = 0, tv_u = 0,
         chattering_index = 0, u_max_abs = 0, e_ave = 0, e_max = 0, ise = 0, itae = 0;
  double reaching_time = std::numeric_limits<double>::quiet_NaN();
  double reaching_level = std::numeric_limits<double>::quiet_NaN();
  long samples = 0;  ///< samples inside the window
};

/// The metrics' names in output order (metrics.json, sweep.csv, summary.md) and members.
struct MetricColumn {
  const char* name;
  double Metrics::*member;
};
inline constexpr MetricColumn kMetricColumns[] = {{"steady_error", &Metrics::steady_error},
                                                  {"settling_time", &Metrics::settling_time},
                                                  {"first_entry_time", &Metrics::first_entry_time},
                                                  {"iau", &Metrics::iau},
                                                  {"tv_u", &Metrics::tv_u},
                                                  {"chattering_index", &Metrics::chattering_index},
                                                  {"u_max_abs", &Metrics::u_max_abs},
                                                  {"e_ave", &Metrics::e_ave},
                                                  {"e_max", &Metrics::e_max},
                                                  {"ise", &Metrics::ise},
                                                  {"itae", &Metrics::itae},
                                                  {"reaching_time", &Metrics::reaching_time},
                                                  {"reaching_level", &Metrics::reaching_level}};
static_assert(sizeof(kMetricColumns) / sizeof(kMetricColumns[0]) * sizeof(double) + sizeof(long) ==
                  sizeof(Metrics),
              "every double member of Metrics is a metric column");

/// The factor of reaching_level over the steady band of |s|.
inline constexpr double kReachingBandFactor = 2.0;
/// The entries of reaching_time's record (64 bytes each, inside the accumulator).
inline constexpr std::size_t kMaxReachingRecords = 1024;

class MetricsAccumulator {
 public:
  /// end_time: the time of the run's last sample (the steady window ends there, or at
  /// window_end if that is earlier). band: the absolute band of settling_time and
  /// first_entry_time (metrics_band()).
  MetricsAccumulator(const MetricsConfig& config, double sample_time, double end_time, double band);
  void add(double t, double e1, double s, double u);
  Metrics finish() const;

 private:
  MetricsConfig c_;
  double T_;
  double band_;
  double steady_from_;
  Metrics m_;
  double sum_e1_ = 0.0;
  double last_u_ = 0.0;
  bool any_ = false;
  double steady_max_ = 0.0;
  double first_t_ = 0.0, last_t_ = 0.0;
  double prev_t_ = 0.0, prev_abs_e1_ = 0.0;  ///< the previous sample in the window
  bool entered_ = false;                     ///< first_entry_time is set
  bool outside_ = false;                     ///< the previous sample was outside the band
  bool ever_outside_ = false;
  double settled_at_ = 0.0;  ///< the crossing after the last sample outside, once inside
  // reaching_time: the first sample, then each segment from sample k to k + 1 that came
  // nearer to 0 than every earlier one (its least |s|, 0 where s changes sign), oldest
  // first, until one is within the tolerance. An entry is a block of `count` such segments:
  // the first in full, the rest as their stretch (to stretch_t1, at least |s| =
  // stretch_nearest); blocks hold one segment until the array is full, then 2, 4, ...
  struct Record {
    double t0, s0, t1, s1;
    double nearest;                      ///< the least |s| on the first segment
    double stretch_t1, stretch_nearest;  ///< where the block ends and its least |s|
    long count;
  };
  void add_reaching(double t, double s);
  double reaching_time(double level) const;
  std::array<Record, kMaxReachingRecords> records_{};
  std::size_t n_records_ = 0;
  long stride_ = 1;                                           ///< the segments a block holds
  double nearest_ = std::numeric_limits<double>::infinity();  ///< of the newest record
  double prev_s_ = 0.0;
  double last_abs_s_ = 0.0;
  double steady_max_s_ = 0.0;
};

}  // namespace adrcsm::sim
