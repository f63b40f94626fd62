// adrcsm tune: gains that minimise a formula in the metrics, under constraints, over a box
// of scenario keys, on one scenario or robustly over Monte Carlo draws (docs/tuning.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "run/outcome.hpp"

namespace adrcsm::tune {

struct TuneOptions {
  std::filesystem::path scenario;
  std::string controller;                ///< --controller; empty: the scenario's only one
  std::vector<std::string> frees;        ///< --free KEY=LO:HI[:log|:linear]
  std::string objective;                 ///< --objective: a formula in the metric names
  std::vector<std::string> constraints;  ///< --constraint "LHS <= RHS" | "LHS >= RHS"
  std::vector<std::string> sets;         ///< --set, applied to every run
  std::vector<std::string> varies;       ///< --vary KEY=uniform(A,B) | KEY=normal(MEAN,SD)
  long samples = 0;                      ///< Monte Carlo draws per evaluation (0: none)
  std::string statistic;                 ///< mean | p95 | max; empty: p95 (with --samples)
  long budget = 100;                     ///< evaluations in all
  std::uint64_t seed = 1;
  int jobs = 1;
  std::filesystem::path out_dir;
  bool figures = true;
  bool quiet = false;
};

/// One evaluation: the free keys' values, and the statistic over its draws of the
/// objective, of each constraint's g (met when g <= 0) and of each metric (formula_names).
struct TuneEvaluation {
  std::string stage;           ///< "scenario", "global" or "local"
  std::vector<double> values;  ///< per free key; NaN: the scenario does not set it
  double objective = 0;        ///< +inf when a draw failed under --statistic max, ...
  std::vector<double> g;       ///< per constraint
  std::vector<double> metrics;
  long failed = 0;      ///< draws that stopped early, drew an invalid value or had no value
  std::string failure;  ///< the first failed draw's reason
  bool in_box = true;   ///< every value is set and inside its box
  bool feasible() const;
};

struct TuneResult {
  std::vector<TuneEvaluation> history;
  std::optional<std::size_t> best;  ///< the best feasible evaluation in the box
  std::size_t closest = 0;          ///< the least violating one, when none is feasible
  std::vector<std::string> keys, metric_names;
};

/// adrcsm tune. The outcome: kOk; kBadInput with the message (one line, without "tune: "),
/// nothing evaluated or written; kFailed with the message where no evaluation met every
/// constraint, or without one where an output failed (its warning says why). Warnings are
/// lines without "tune: "; the progress and the closing "best ..." line (unless quiet) go to
/// stderr. With `result`, also what it found.
run::Outcome run(const TuneOptions& options, TuneResult* result = nullptr);

}  // namespace adrcsm::tune
