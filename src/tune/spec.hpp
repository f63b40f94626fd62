// The arguments of adrcsm tune, parsed and checked without a scenario: the --free keys and
// their boxes, the --statistic of a robust evaluation, and the --objective and --constraint
// formulas in the metric names (muParser).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sweep/spec.hpp"

namespace adrcsm::tune {

/// One --free key: KEY=LO:HI[:log|:linear], LO < HI finite. The search runs over u in
/// [0, 1], the key's value LO + u (HI - LO), or LO (HI / LO)^u on a log scale. The log
/// scale is the default for LO > 0 and HI >= 100 LO (two decades or more); :log needs
/// LO > 0.
struct FreeKey {
  std::string key;
  double lo = 0, hi = 0;
  bool log = false;
  /// The value at u (clamped to [0, 1]); exactly lo at 0 and hi at 1.
  double value_at(double u) const;
  /// The u of a value (clamped to [0, 1]).
  double unit_of(double value) const;
};

/// Throws BadSpec "--free SPEC: why".
FreeKey parse_free(const std::string& spec);

/// How the Monte Carlo draws of one evaluation are reduced to one value.
enum class Statistic { kMean, kP95, kMax };
/// "mean", "p95" or "max"; throws BadSpec "--statistic TEXT: expected mean, p95 or max".
Statistic parse_statistic(const std::string& text);
const char* statistic_key(Statistic s);

/// The statistic of the draws' values, where NaN and +inf are draws that failed (a run
/// that stopped early, an undefined metric) and count as +inf: the mean and the max are
/// then +inf; p95 (linear interpolation between order statistics, as numpy's default) is
/// +inf when it reaches a failed draw. Empty: NaN.
double reduce(std::vector<double> values, Statistic s);

/// The names a formula can use: the metric names (sim::kMetricColumns) for a plant of one
/// channel; NAME_CHANNEL (itae_joint4) for each channel of a plant with more than one.
std::vector<std::string> formula_names(const std::vector<std::string>& channels);

/// An arithmetic formula in named values, parsed by muParser (its operators and functions:
/// + - * / ^, sqrt, log, abs, min, max, ...). Copies share one parser: evaluate on one
/// thread at a time.
class Formula {
 public:
  /// Throws BadSpec "FLAG "TEXT": why", e.g. `--objective "itea": unknown name "itea"
  /// (did you mean "itae"?); the names are steady_error, ...`.
  Formula(const std::string& text, const std::vector<std::string>& names, const std::string& flag);
  /// The formula at values[i] for names[i].
  double operator()(const std::vector<double>& values) const;
  const std::string& text() const { return text_; }
  /// The names it uses, in the order of `names`.
  const std::vector<std::string>& used() const { return used_; }

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
  std::string text_;
  std::vector<std::string> used_;
};

/// --objective: a formula without a comparison (BadSpec "... a comparison belongs in
/// --constraint").
Formula parse_objective(const std::string& text, const std::vector<std::string>& names);

/// --constraint "LHS <= RHS" or "LHS >= RHS" (< and > read the same): its value is
/// g = LHS - RHS, or RHS - LHS for >=, and it is met when g <= 0.
struct Constraint {
  std::string text;
  Formula lhs, rhs;
  bool at_most = true;  ///< <=
  double g(const std::vector<double>& values) const {
    return at_most ? lhs(values) - rhs(values) : rhs(values) - lhs(values);
  }
};

/// Throws BadSpec `--constraint "TEXT": expected LHS <= RHS or LHS >= RHS` and the
/// formulas' errors.
Constraint parse_constraint(const std::string& text, const std::vector<std::string>& names);

}  // namespace adrcsm::tune
