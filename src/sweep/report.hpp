// adrcsm sweep: what a person reads of a sweep. stats.json, stats-<group>.csv, the empirical
// CDFs of a Monte Carlo point (cdf-<group>.csv), summary.md and the figures, written as the
// grid points end (docs/sweeps.md describes every file).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "report/output_dir.hpp"
#include "scenario/scenario.hpp"
#include "sweep/stats.hpp"

namespace adrcsm::sweep {

struct SweepDesign {
  std::string scenario;  ///< the scenario's name
  std::vector<std::string> axis_keys;
  std::vector<std::vector<double>> axis_values;
  std::vector<std::string> varies;  ///< the --vary specs as given
  long samples = 0;                 ///< draws per grid point, 0: a grid without draws
  std::uint64_t seed = 1;
  long runs = 0;
  std::vector<std::string> groups;          ///< "BRL", or "BRL (joint4)" on several channels
  std::vector<std::string> group_stems;     ///< file name parts: "BRL", "BRL-joint4"
  std::vector<std::string> group_names;     ///< the controllers' names
  std::vector<std::string> group_channels;  ///< the channels' names ("" on one channel)
  std::vector<std::string> metrics;         ///< the metrics shown
  scenario::PlotSpec plot;                  ///< the units' words
  bool log = false;                         ///< --log: log scales wherever values are positive
};

class SweepReport {
 public:
  /// Opens stats.json and the stats-<group>.csv files in `dir` (the staging folder).
  SweepReport(std::filesystem::path dir, SweepDesign design);
  ~SweepReport();

  /// One group's result of one run of the current grid point.
  void add(std::size_t group, const sim::SimStatus& status, const sim::Metrics& metrics);
  /// The current point's runs are all added: writes its statistics and starts the next.
  void end_point(const std::vector<double>& grid_values);
  /// Closes the data files (throws std::runtime_error on a write error).
  void commit();
  /// Draws the figures (docs/sweeps.md); returns the PNG names, and the problems in
  /// `message` (empty if none). ok is false when a figure failed.
  std::vector<std::string> draw_figures(std::string& message, bool& ok);
  /// summary.md, naming the figures.
  void write_summary(const std::vector<std::string>& figures);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adrcsm::sweep
