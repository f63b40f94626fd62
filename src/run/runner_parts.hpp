// adrcsm run: what the runner's two halves share, internal to src/run: the closed loop
// (runner.cpp) and the [reaching] scenario (reaching_scenario.cpp).
#pragma once

#include "report/figures.hpp"
#include "run.hpp"

namespace adrcsm::run::detail {

/// Records the figures drawn, or why they are missing (also on stderr).
void add_figures(const scenario::Scenario& sc, const report::FigureResult& fig, RunOutcome& out);

/// The run of a [reaching] scenario into opt.out_dir: reaching.csv, metrics.json, summary.md
/// and the figure of s(t).
RunOutcome run_reaching(const scenario::Scenario& sc, const RunOptions& opt);

}  // namespace adrcsm::run::detail
