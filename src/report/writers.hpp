// adrcsm outputs: traces, metrics.json and summary.md (written into an OutputDir).
#pragma once

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "../sim/metrics.hpp"
#include "../sim/simulate.hpp"
#include "output_dir.hpp"

namespace adrcsm::report {

/// Appends v in the shortest form that reads back to the same double; every NaN as "nan"
/// (never "-nan"), infinities as "inf" and "-inf".
void append_number(std::string& out, double v);
/// append_number() into a new string.
std::string number_text(double v);

/// Header of every trace file: the names of sim::kTraceColumns, comma-separated.
std::string trace_header();

/// Streams trace rows as CSV in full double precision (shortest round-trip form),
/// keeping every decimate-th row.
class TraceWriter {
 public:
  TraceWriter(const std::filesystem::path& path, long decimate = 1);
  void write(const sim::TraceRow& row);
  void commit() { file_.commit(); }

 private:
  OutputFile file_;
  long decimate_, count_ = 0;
  std::string line_;
};

struct ChannelMetrics {
  std::string channel;  ///< "" for a single-channel plant
  sim::Metrics metrics;
};

struct ControllerResult {
  std::string name;
  std::string law, observer;
  std::vector<ChannelMetrics> channels;
  sim::SimStatus status;          ///< how the run ended
  SampledParams<double> sampled;  ///< the law's sampled form (cap, kappa, implicit)
  /// The band of settling_time and first_entry_time [output units] (sim::metrics_band).
  double band = std::numeric_limits<double>::quiet_NaN();
  /// The least reaching_level (metrics.reaching_tolerance).
  double reaching_tolerance = std::numeric_limits<double>::quiet_NaN();
};

/// A metric's column heading in a Markdown table, with the threshold it is measured against
/// where it has one: "settling_time (\|e1\| <= 1e-05)", "first_entry_time (...)",
/// "reaching_time (\|s\| <= max(0.001, 2 x steady max \|s\|))" (reaching_level); the name
/// alone otherwise (or where the threshold is NaN).
std::string metric_heading(const std::string& metric, double band, double reaching_tolerance);

/// How a law's sampled form reads in a table: "" (the law as it is), "sampled-safe" (the
/// deadbeat cap: kappa = inf or layer = 0), "sampled-safe, kappa = 150, layer = 0.001"
/// (", layer" left out where it is inf), "implicit".
std::string sampled_words(const SampledParams<double>& sampled);

/// metrics.json: {"scenario": ..., "band": ..., "controllers": [{"name": ..., "metrics":
/// {...}}]}, band that of the first result (every controller of a scenario has the same); a
/// multi-channel plant adds "channels": [{"name": ..., "metrics": {...}}] and "metrics"
/// is the first channel's. A metric that is not defined (NaN) is null.
void write_metrics_json(const std::filesystem::path& path, const std::string& scenario,
                        const std::vector<ControllerResult>& results);

/// summary.md: one table, controllers (and channels) as rows, metrics as columns.
void write_summary(const std::filesystem::path& path, const std::string& scenario,
                   const std::string& description, const std::vector<ControllerResult>& results);

/// The metric names in output order, and one metric by name.
const std::vector<std::string>& metric_names();
double metric_value(const sim::Metrics& m, const std::string& name);

}  // namespace adrcsm::report
