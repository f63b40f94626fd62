// adrcsm sweep: one scenario over a grid of keys and Monte Carlo draws, on threads and MPI
// ranks, with statistics per grid point (docs/sweeps.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "run/outcome.hpp"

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
};

/// adrcsm sweep. The outcome: kOk; kBadInput with the message (one line, without "sweep: "),
/// nothing run or published; kFailed where a run stopped early or an output was not written,
/// what was written published and the warnings saying why. Warnings are lines without
/// "sweep: ". The progress and the closing "N runs, results in ..." line (unless quiet) go
/// to stderr as the sweep runs. An output folder that cannot be made or published throws.
run::Outcome run(const SweepOptions& options);

}  // namespace adrcsm::sweep
