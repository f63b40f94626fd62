// adrcsm tune, internal to src/tune: the checked problem, the budget's split between the
// stages, the choice of the best evaluation, and the outputs (report.cpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "run/outcome.hpp"
#include "scenario/scenario.hpp"
#include "tune/spec.hpp"
#include "tune/tune.hpp"

namespace adrcsm::tune {

/// A tune's arguments, checked against the scenario.
struct TuneSpec {
  std::string controller;
  std::vector<FreeKey> keys;
  std::vector<std::string> key_specs;  ///< the --free arguments
  std::vector<double> start;           ///< the scenario's value of each key; NaN: not set
  std::vector<sweep::Vary> varies;
  Statistic statistic = Statistic::kP95;
  std::vector<std::string> channels;  ///< the plant's channel names ("" for one channel)
  std::vector<std::string> names;     ///< formula_names(channels)
  std::optional<Formula> objective;
  std::vector<Constraint> constraints;
};

/// Fills spec from the options; returns "" or the problem, one line without "tune: ".
std::string make_spec(const TuneOptions& opt, const scenario::ScenarioFile& file,
                      const scenario::Scenario& nominal, TuneSpec& spec);

/// The evaluations of the global and the local stage after evaluation 0 (budget - 1 in
/// all): the local stage gets 40 % (at least 2 n + 3, BOBYQA's start and two steps), unless
/// that leaves the global stage fewer than 2 n + 1 (DIRECT's first iteration): then none.
struct StagePlan {
  long global = 0, local = 0;
};
StagePlan stage_plan(long budget, std::size_t keys);

/// The feasible evaluation in the box with the lowest objective (the first of equals).
std::optional<std::size_t> pick_best(const std::vector<TuneEvaluation>& history);
/// The evaluation in the box whose constraints are violated least: the sum over the
/// constraints of max(0, g) / (the largest |g| of that constraint in the history); a
/// failed one counts as violating by 1 each. The first of equals.
std::size_t closest(const std::vector<TuneEvaluation>& history);

/// Writes tune.json, history.csv, summary.md, the convergence figure and, when an
/// evaluation met every constraint, tuned.toml and the tuned run (tuned/) into
/// opt.out_dir, whole or not at all. The outcome: kFailed with the message when none met
/// every constraint, kFailed where an output failed (a warning says why), else kOk.
run::Outcome write_tune_outputs(const TuneOptions& opt, const TuneSpec& spec,
                                const scenario::ScenarioFile& file, const TuneResult& found);

}  // namespace adrcsm::tune
