// adrcsm sweep: one scenario over a grid of keys and Monte Carlo draws, on threads and MPI
// ranks, with statistics per grid point (docs/sweeps.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace adrcsm::sweep {

/// The most runs one sweep may have: the product of the --grid COUNTs and --samples.
inline constexpr long kMaxSweepRuns = 10000000;
struct SweepOptions {
  std::filesystem::path scenario;
  std::vector<std::string> sets;    ///< --set, applied to every run
  std::vector<std::string> grids;   ///< KEY=START:STOP:COUNT
  std::vector<std::string> varies;  ///< KEY=uniform(A,B) | KEY=normal(MEAN,SD)
  long samples = 0;                 ///< Monte Carlo draws per grid point (0: none)
  std::uint64_t seed = 1;
  int jobs = 1;
  std::filesystem::path out_dir;
  /// --metric: the metrics of summary.md, stats.json and the figures, each a name or a
  /// comma-separated list, or "all"; empty: kDefaultSweepMetrics (stats.hpp).
  std::vector<std::string> metrics;
  /// --controllers: the controllers that run, each a name or a comma-separated list; empty:
  /// the one whose keys are swept when every swept key is one controller's, else all.
  std::vector<std::string> controllers;
  bool log = false;     ///< --log: log scales wherever the values are positive
  long trace_run = -1;  ///< write full outputs of this run, -1: none
  bool figures = true;
  bool quiet = false;
  bool mat = false;  ///< also sweep.mat (report/mat.hpp), sweep.csv's columns
  /// Receives the message of bad input (one "sweep: ..." line, no newline) before sweep()
  /// returns 2; empty: the message goes to stderr.
  std::function<void(const std::string&)> on_error;
};

/// adrcsm sweep: returns the exit code (0 done, 1 a run stopped early, 2 bad input).
int run(const SweepOptions& options);

}  // namespace adrcsm::sweep
