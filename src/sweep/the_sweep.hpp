// adrcsm sweep: one sweep as a class, internal to src/sweep: its runs checked before any runs
// (sweep.cpp) and then run and written (sweep_outputs.cpp).
#pragma once

#include <fmt/format.h>

#include <optional>
#include <string>
#include <vector>

#include "report/writers.hpp"
#include "run/outcome.hpp"
#include "scenario/scenario.hpp"
#include "sim/random.hpp"
#include "sweep/parallel.hpp"
#include "sweep/report.hpp"
#include "sweep/spec.hpp"
#include "sweep/sweep.hpp"

namespace adrcsm::sweep::detail {

inline std::string value_text(double v) { return fmt::format("{}", v); }

/// One sweep: its runs, checked before any runs (prepare), then run and written (execute).
class Sweep {
 public:
  explicit Sweep(const SweepOptions& opt) : opt_(opt) {}

  /// Parses and checks everything a run needs; 0, or the exit code of bad input (reported).
  int prepare() {
    if (const int code = read_specs()) return code;
    if (const int code = read_file()) return code;
    if (const int code = check_swept_keys()) return code;
    if (const int code = choose_controllers()) return code;
    if (opt_.trace_run >= total_)
      return fail("--trace-run %ld: there are runs 0 to %ld", opt_.trace_run, total_ - 1);
    for (const auto& a : axes_) columns_.push_back(a.key);
    for (const auto& v : varies_) columns_.push_back(v.key);
    return check_grid_values();
  }

  /// Runs every run, writes sweep.csv (and .mat), the statistics, the figures and the
  /// summary, and publishes the folder; the exit code.
  int execute();

  /// What the sweep tells its caller: the bad input (fail), the warnings (warn), and kFailed
  /// where a run stopped early or an output was not written.
  const run::Outcome& outcome() const { return outcome_; }
  /// The sweep's end: execute()'s exit code 1 becomes kFailed (its warnings say why).
  void finished(int code) {
    if (code == 1 && outcome_.ok()) outcome_.status = run::Outcome::Status::kFailed;
  }

 private:
  /// Records the bad input (printf-style, one line without the command's name); returns 2.
  [[gnu::format(printf, 2, 3)]] int fail(const char* format, ...);
  /// Records a warning (printf-style, one line without the command's name).
  [[gnu::format(printf, 2, 3)]] void warn(const char* format, ...);

  int read_specs();
  int read_file();
  int check_swept_keys();
  int choose_controllers();
  int check_grid_values();
  SweepDesign design() const;
  struct Outputs;
  void emit(Outputs& o, long i, RunResults& results) const;
  int finish(Outputs& o);
  std::string header() const;
  std::string row_text(long i, const std::vector<double>& values, const report::ControllerResult& r,
                       const report::ChannelMetrics& ch) const;

  /// Run i's values (grid axes, then the draws), computed when needed: a sweep keeps no
  /// per-run scenario, so its memory before the runs does not grow with them.
  std::vector<double> run_values(long i) const {
    long rest = i / draws_;
    std::vector<double> row(axes_.size());
    for (std::size_t a = axes_.size(); a-- > 0;) {
      const long n = static_cast<long>(axes_[a].values.size());
      row[a] = axes_[a].values[rest % n];
      rest /= n;
    }
    sim::SplitMix64 s = sim::stream_for(opt_.seed, static_cast<std::uint64_t>(i));
    for (const auto& v : varies_) row.push_back(draw(v, s));
    return row;
  }
  /// The --set overrides with the first `keep` of run i's values.
  std::vector<std::string> run_overrides(long i, std::size_t keep) const {
    const std::vector<double> row = run_values(i);
    std::vector<std::string> sets = opt_.sets;
    for (std::size_t c = 0; c < keep; ++c) sets.push_back(columns_[c] + "=" + value_text(row[c]));
    return sets;
  }
  /// Run i's scenario, or the first line of why its draw is invalid.
  std::optional<scenario::Scenario> load_run(long i, std::string& why) const;
  /// The result of a run whose draw was invalid: every controller and channel, no metrics.
  std::vector<report::ControllerResult> invalid_result(const std::string& why) const;

  const SweepOptions& opt_;
  run::Outcome outcome_;
  std::vector<Axis> axes_;
  std::vector<Vary> varies_;
  std::vector<std::string> metrics_, columns_, running_names_;
  long draws_ = 1, total_ = 0;
  std::optional<scenario::ScenarioFile> file_;
  scenario::Scenario nominal_;
};

}  // namespace adrcsm::sweep::detail
