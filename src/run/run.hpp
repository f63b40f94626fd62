// The runner: a scenario to its outputs, reaching times by closed form and integration,
// and the reproduction report (src/sweep and src/tune build on it).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "band_study.hpp"
#include "noise_study.hpp"
#include "report/writers.hpp"
#include "scenario/factories.hpp"

namespace adrcsm::run {

struct RunOptions {
  std::filesystem::path out_dir;
  bool figures = true;
  bool quiet = false;
  long decimate = 1;
  bool csv = true;   ///< trace-NAME.csv (the figures are drawn from them)
  bool mat = false;  ///< trace-NAME.mat (report/mat.hpp)
};

struct ReachingRow {
  std::string name, type;
  ReachKind kind;
  double analytic;                ///< NaN where there is no closed form
  std::optional<double> numeric;  ///< none: not reached within the horizon
  /// An asymptotic law whose integration crossed 0 anyway (s rounded to 0 or past it in the
  /// subnormals, or a slope too steep for the time-left test): that time, and numeric none.
  std::optional<double> rounded_to_zero{};
  double horizon = 0.0;  ///< how long the integration ran at most [s]
  /// The integration gave up after this many steps, neither at s = 0 nor at the horizon
  /// (numeric none): not a finding about the law.
  std::optional<long> gave_up_after{};
  std::string refused{};  ///< why the integration was not run (numeric none); empty if it ran
  /// |numeric - closed form| / closed form, set when a finite closed form and the numeric
  /// time differ by more than kReachingAgreement, or the integration did not reach 0.
  std::optional<double> disagreement{};
};

/// The relative difference between the closed-form and the numeric reaching time above
/// which a row says they disagree.
inline constexpr double kReachingAgreement = 1e-3;

/// A law's reaching time from s0 by its closed form and by numeric_reaching_time (up to
/// 10 x the closed form + 1 s for a finite-time law, t_max otherwise). The closed form's
/// kind is a theorem: a numeric crossing of an asymptotic law is kept as rounded_to_zero.
ReachingRow reaching_row(const std::string& name, const sim::LawConfig& law, double s0,
                         double t_max);

/// The numeric column: seconds to 9 decimals, "not reached", "not reached (s rounded to
/// 0 at T s; the law is asymptotic)", "integration gave up after N steps (at t = T s)" or
/// "refused: REASON"; with ", disagrees with the closed form by X %" where it does.
std::string numeric_text(const ReachingRow& row);

/// The closed-form column of a reaching-time table: seconds to 9 decimals, "asymptotic"
/// or "no closed form".
std::string closed_form_text(const ReachingRow& row);

struct RunOutcome {
  bool ok = true;  ///< every run completed and every output was written
  std::vector<report::ControllerResult> results;
  std::vector<ReachingRow> reaching;       ///< [reaching] scenarios
  std::vector<BandStudyRow> band_study;    ///< [band_study] scenarios
  std::vector<NoiseStudyRow> noise_study;  ///< [noise_study] scenarios
  std::vector<std::string> figures;        ///< figure files, relative to out_dir
  std::string figure_message;              ///< why figures are missing, if they are
};

/// Receives every row of a scenario's runs: the controller's index in sc.controllers, the
/// channel and the row, in time order for each controller and channel.
using ScenarioRowSink =
    std::function<void(std::size_t controller, int channel, const sim::TraceRow& row)>;

/// Simulates every controller of a closed-loop scenario; writes traces to trace_dir when
/// it is given (every decimate-th row) and hands every row to `rows` when it is set (the
/// Python module's in-memory traces). With neither, metrics only (the true e3 is then
/// not computed).
std::vector<report::ControllerResult> simulate_scenario(const scenario::Scenario& sc,
                                                        const std::filesystem::path* trace_dir,
                                                        long decimate, bool quiet,
                                                        const ScenarioRowSink& rows = {});

/// Runs a scenario and writes its outputs to options.out_dir (created).
RunOutcome run_scenario(const scenario::Scenario& sc, const RunOptions& options);

/// What numeric_reaching() found: the time s reached 0 (kReached), that it did not before
/// t_max (kNotReached), that the integration gave up after `steps` steps at t = `seconds`
/// (kGaveUp), or that it was not run, for `reason` (kRefused).
struct NumericReaching {
  enum class Status { kReached, kNotReached, kGaveUp, kRefused };
  Status status = Status::kNotReached;
  double seconds = 0.0;
  long steps = 0;
  std::string reason{};
};

/// First time s' = law(s) from s0 reaches 0, by Boost.Odeint's adaptive Dormand-Prince
/// stepper with dense output and bisection on the crossing step. Refused for an s0 that is
/// not finite or subnormal, or where s' is not finite at s0; gives up after 1e6 steps.
NumericReaching numeric_reaching(const sim::LawConfig& law, double s0, double t_max);

/// numeric_reaching()'s time; none when s did not reach 0, gave up or was refused.
std::optional<double> numeric_reaching_time(const sim::LawConfig& law, double s0, double t_max);

/// Writes out_dir/report.md for every scenario under scenario_dir; returns the exit code.
int reproduce(const std::filesystem::path& scenario_dir, const std::filesystem::path& out_dir,
              bool quiet);

}  // namespace adrcsm::run
