// adrcsm sweep: a scenario over a grid of parameter values and/or Monte Carlo draws.
//
// Runs are numbered in a fixed order: the product of the --grid axes (the first axis
// slowest), each repeated --samples times with fresh draws for the --vary keys. Draw j of
// run i comes from a stream seeded by (seed, i) alone, so the rows, their order and their
// bytes do not depend on --jobs (or, with MPI, on the number of ranks).
#include "sweep/sweep.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <thread>

#include "report/figures.hpp"
#include "run/progress.hpp"
#include "run/run.hpp"
#include "scenario/overrides.hpp"
#include "scenario/reader.hpp"
#include "sim/random.hpp"
#include "sim/text.hpp"
#include "sweep/mat.hpp"
#include "sweep/parallel.hpp"
#include "sweep/report.hpp"
#include "sweep/spec.hpp"
#include "sweep/stats.hpp"
#include "sweep/swept_keys.hpp"

namespace adrcsm::sweep {
namespace {

/// Reports a bad-input message (printf-style, "sweep: ...\n") through opt.on_error, or on
/// stderr when it is not set; returns the exit code of bad input, 2.
[[gnu::format(printf, 2, 3)]] int fail(const SweepOptions& opt, const char* format, ...) {
  va_list args;
  va_start(args, format);
  std::string text = sim::vprintf_text(format, args);
  va_end(args);
  if (opt.on_error) {
    while (!text.empty() && text.back() == '\n') text.pop_back();
    opt.on_error(text);
  } else {
    std::fputs(text.c_str(), stderr);
  }
  return 2;
}

std::string value_text(double v) { return fmt::format("{}", v); }

// The names of a comma-separated list (or several), in the order given, each once.
std::vector<std::string> split_names(const std::vector<std::string>& given) {
  std::vector<std::string> out;
  for (const std::string& text : given)
    for (std::size_t start = 0;;) {
      const std::size_t comma = text.find(',', start);
      const std::string name = text.substr(start, comma - start);
      if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  return out;
}

// Progress on stderr once the sweep has run a second; thread safe.
class SweepProgress {
 public:
  SweepProgress(long total, bool quiet) : line_("sweep", total, quiet) {}
  void end() { line_.end(); }
  void done_one() { line_.show(++done_, "runs"); }

 private:
  run::ProgressLine line_;
  std::atomic<long> done_{0};
};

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
      return fail(opt_, "sweep: --trace-run %ld: there are runs 0 to %ld\n", opt_.trace_run,
                  total_ - 1);
    for (const auto& a : axes_) columns_.push_back(a.key);
    for (const auto& v : varies_) columns_.push_back(v.key);
    return check_grid_values();
  }

  /// Runs every run, writes sweep.csv (and .mat), the statistics, the figures and the
  /// summary, and publishes the folder; the exit code.
  int execute();

 private:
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
  std::vector<Axis> axes_;
  std::vector<Vary> varies_;
  std::vector<std::string> metrics_, columns_, running_names_;
  long draws_ = 1, total_ = 0;
  std::optional<scenario::ScenarioFile> file_;
  scenario::Scenario nominal_;
};

int Sweep::read_specs() {
  try {
    for (const auto& g : opt_.grids) axes_.push_back(parse_grid(g));
    for (const auto& v : opt_.varies) varies_.push_back(parse_vary(v));
    metrics_ = sweep_metrics(opt_.metrics);
  } catch (const std::exception& e) {
    return fail(opt_, "sweep: %s\n", scenario::one_line(e.what()).c_str());
  }
  if (axes_.empty() && varies_.empty())
    return fail(opt_, "sweep: nothing to sweep; give --grid and/or --samples with --vary\n");
  if (!varies_.empty() && opt_.samples < 1)
    return fail(opt_, "sweep: --vary needs --samples N with N >= 1\n");
  if (opt_.samples > 0 && varies_.empty())
    return fail(opt_, "sweep: --samples needs at least one --vary\n");
  // The runs: every grid point (first axis slowest) times the Monte Carlo draws.
  draws_ = std::max(1L, opt_.samples);
  try {
    std::vector<long> counts;
    for (const auto& a : axes_) counts.push_back(static_cast<long>(a.values.size()));
    total_ = count_runs(counts, opt_.samples);
  } catch (const BadSpec& e) {
    return fail(opt_, "sweep: %s\n", e.what());
  }
  return 0;
}

// The file, read once, with the --set overrides alone: its errors are no run's.
int Sweep::read_file() {
  try {
    file_.emplace(opt_.scenario);
    nominal_ = file_->load(opt_.sets);
  } catch (const scenario::ScenarioError& e) {
    return fail(opt_, "sweep: %s\n", e.what());
  }
  if (nominal_.reaching)
    return fail(opt_, "sweep: %s is a [reaching] scenario; sweep runs closed loops\n",
                opt_.scenario.c_str());
  return 0;
}

// Every swept key must be one a run reads, or every run is the nominal one.
int Sweep::check_swept_keys() {
  struct Swept {
    std::string key, spec;
    double probe;  // a value to load it with
  };
  std::vector<Swept> swept;
  for (std::size_t a = 0; a < axes_.size(); ++a)
    swept.push_back({axes_[a].key, "--grid " + opt_.grids[a], axes_[a].values.front()});
  for (std::size_t v = 0; v < varies_.size(); ++v)
    swept.push_back({varies_[v].key, "--vary " + opt_.varies[v],
                     varies_[v].normal ? varies_[v].a : 0.5 * (varies_[v].a + varies_[v].b)});
  for (std::size_t k = 0; k < swept.size(); ++k) {
    const Swept& w = swept[k];
    std::string problem;
    for (std::size_t j = 0; j < k && problem.empty(); ++j)
      if (swept[j].key == w.key) problem = w.key + " is swept already by " + swept[j].spec;
    if (problem.empty()) problem = swept_key_problem(*file_, nominal_, opt_.sets, w.key, w.probe);
    if (!problem.empty())
      return fail(opt_, "sweep: %s: %s\n", scenario::one_line(w.spec).c_str(), problem.c_str());
  }
  return 0;
}

// Which controllers run: --controllers, else the one whose keys every swept key is, else
// all. A controller left out runs no more than it would show.
int Sweep::choose_controllers() {
  std::vector<std::string> swept_specs, owners;
  for (std::size_t a = 0; a < axes_.size(); ++a) {
    swept_specs.push_back("--grid " + opt_.grids[a]);
    owners.push_back(controller_of(axes_[a].key, nominal_.controllers));
  }
  for (std::size_t v = 0; v < varies_.size(); ++v) {
    swept_specs.push_back("--vary " + opt_.varies[v]);
    owners.push_back(controller_of(varies_[v].key, nominal_.controllers));
  }
  std::vector<std::string> all_names;
  for (const auto& c : nominal_.controllers) all_names.push_back(c.name);
  std::vector<std::string> running;
  if (!opt_.controllers.empty()) {
    running = split_names(opt_.controllers);
    for (const auto& name : running)
      if (std::find(all_names.begin(), all_names.end(), name) == all_names.end())
        return fail(opt_,
                    "sweep: --controllers: no controller named \"%s\"; the scenario has: %s\n",
                    name.c_str(), scenario::join(all_names).c_str());
    for (std::size_t k = 0; k < owners.size(); ++k)
      if (!owners[k].empty() &&
          std::find(running.begin(), running.end(), owners[k]) == running.end())
        return fail(opt_, "sweep: %s: sweeps a key of %s, which --controllers leaves out\n",
                    scenario::one_line(swept_specs[k]).c_str(), owners[k].c_str());
  } else if (!owners.empty() && !owners[0].empty() &&
             std::all_of(owners.begin(), owners.end(),
                         [&](const std::string& o) { return o == owners[0]; })) {
    running = {owners[0]};
    if (!opt_.quiet && all_names.size() > 1)
      std::fprintf(stderr,
                   "sweep: every swept key is %s's: runs %s only (--controllers names more)\n",
                   owners[0].c_str(), owners[0].c_str());
  } else {
    running = all_names;
  }
  // In the scenario's order, whatever the order of --controllers.
  std::erase_if(nominal_.controllers, [&](const scenario::ControllerSpec& c) {
    return std::find(running.begin(), running.end(), c.name) == running.end();
  });
  for (const auto& c : nominal_.controllers) running_names_.push_back(c.name);
  return 0;
}

// A grid value or a --set is chosen: one outside its key's range refuses the sweep before
// anything runs (each grid point is loaded once here, then dropped). A random draw outside
// it fails that run alone (completed = false, reason = invalid-draw).
int Sweep::check_grid_values() {
  for (long i = 0; i < total_; i += draws_) {
    try {
      file_->load(run_overrides(i, axes_.size()));
    } catch (const scenario::ScenarioError& e) {
      const std::vector<double> row = run_values(i);
      std::string which;
      for (std::size_t c = 0; c < axes_.size(); ++c)
        which += (which.empty() ? "" : ", ") + columns_[c] + " = " + value_text(row[c]);
      return fail(opt_, "sweep: run %ld (%s): %s\n", i, which.c_str(), e.what());
    }
  }
  return 0;
}

std::optional<scenario::Scenario> Sweep::load_run(long i, std::string& why) const {
  try {
    scenario::Scenario sc = file_->load(run_overrides(i, columns_.size()));
    std::erase_if(sc.controllers, [&](const scenario::ControllerSpec& c) {
      return std::find(running_names_.begin(), running_names_.end(), c.name) ==
             running_names_.end();
    });
    // A Monte Carlo run draws its own noise; a grid point keeps the scenario's (every point
    // is then compared under the same noise, and is what adrcsm run --set gives).
    if (opt_.samples > 0)
      sc.simulation.seed =
          sim::run_noise_seed(sc.simulation.seed, opt_.seed, static_cast<std::uint64_t>(i));
    return sc;
  } catch (const scenario::ScenarioError& e) {
    const std::string text = e.what();
    why = text.substr(0, text.find('\n'));
    return std::nullopt;
  }
}

std::vector<report::ControllerResult> Sweep::invalid_result(const std::string& why) const {
  std::vector<report::ControllerResult> rows;
  const auto plant = scenario::make_plant(nominal_.plant);
  for (const auto& c : nominal_.controllers) {
    report::ControllerResult r;
    r.name = c.name;
    r.status.reason = sim::StopReason::kInvalidDraw;
    r.status.message = why;
    for (int ch = 0; ch < plant->channels(); ++ch)
      r.channels.push_back({plant->channel_name(ch), {}});
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string Sweep::header() const {
  std::string h = "run";
  for (const auto& c : columns_) h += "," + c;
  h += ",controller,channel,completed,reason";
  for (const auto& m : report::metric_names()) h += "," + m;
  return h;
}

std::string Sweep::row_text(long i, const std::vector<double>& values,
                            const report::ControllerResult& r,
                            const report::ChannelMetrics& ch) const {
  const auto& metric_list = report::metric_names();
  std::string line = std::to_string(i);
  for (double v : values) line += "," + value_text(v);
  line += "," + r.name + "," + ch.channel + "," + (r.status.ok() ? "true" : "false") + "," +
          sim::reason_key(r.status.reason);
  if (r.status.reason == sim::StopReason::kInvalidDraw) {
    for (std::size_t m = 0; m < metric_list.size(); ++m) line += ",nan";
    return line;
  }
  for (const auto& m : metric_list) line += "," + value_text(report::metric_value(ch.metrics, m));
  return line;
}

// The statistics per grid point: the groups are the running controllers' channels, in the
// order of a run's results.
SweepDesign Sweep::design() const {
  SweepDesign design;
  design.scenario = nominal_.name;
  design.varies = opt_.varies;
  design.samples = opt_.samples;
  design.seed = opt_.seed;
  design.runs = total_;
  design.metrics = metrics_;
  design.plot = nominal_.plot;
  design.log = opt_.log;
  for (const auto& a : axes_) {
    design.axis_keys.push_back(a.key);
    design.axis_values.push_back(a.values);
  }
  const auto plant = scenario::make_plant(nominal_.plant);
  for (const auto& c : nominal_.controllers)
    for (int ch = 0; ch < plant->channels(); ++ch) {
      const std::string channel = plant->channels() > 1 ? plant->channel_name(ch) : "";
      design.groups.push_back(channel.empty() ? c.name : c.name + " (" + channel + ")");
      design.group_stems.push_back(channel.empty() ? c.name : c.name + "-" + channel);
      design.group_names.push_back(c.name);
      design.group_channels.push_back(channel);
    }
  return design;
}

/// What rank 0 writes as the runs arrive, and what it has counted.
struct Sweep::Outputs {
  std::optional<report::OutputDir> dir;
  std::filesystem::path out_dir;
  std::optional<report::OutputFile> csv;
  std::optional<SweepTable> mat;  // --format csv,mat: sweep.mat
  std::optional<SweepReport> report;
  bool ok = true;
  long invalid_count = 0, first_invalid = -1, stopped_count = 0, emitted = 0;
  std::string first_invalid_why;
};

int Sweep::execute() {
  // Rank 0 writes; rows go out block by block as run_each() delivers them in index order,
  // so the sweep's memory does not grow with its runs.
  const bool writer = mpi_rank() == 0;
  Outputs o;
  if (writer) {
    o.dir.emplace(opt_.out_dir);
    o.out_dir = o.dir->path();
    if (opt_.mat) o.mat.emplace(columns_, report::metric_names());
    o.csv.emplace(o.out_dir / "sweep.csv");
    o.csv->stream() << header() << '\n';
    o.report.emplace(o.out_dir, design());
  }
  constexpr long kBlock = 1024;  // runs between the checks of the output (run_each)
  SweepProgress progress(total_, opt_.quiet);
  const bool wrote = run_each(
      total_, opt_.jobs,
      [&](long i) {
        std::string why;
        const auto sc = load_run(i, why);
        auto r = sc ? run::simulate_scenario(*sc, nullptr, 1, true) : invalid_result(why);
        progress.done_one();
        return r;
      },
      [&](long i, RunResults& results) { emit(o, i, results); }, kBlock,
      // A write to sweep.csv failed (the disk is full): the runs end at the next block.
      [&] { return writer && !o.csv->write_error().empty(); });
  progress.end();
  if (!wrote) return 0;  // a worker rank: rank 0 writes
  return finish(o);
}

// Run i's rows into sweep.csv (and .mat) and its metrics into the statistics.
void Sweep::emit(Outputs& o, long i, RunResults& results) const {
  const std::vector<double> values = run_values(i);
  bool stopped = false;
  for (const auto& r : results) {
    o.ok = o.ok && r.status.ok();
    stopped = stopped || (!r.status.ok() && r.status.reason != sim::StopReason::kInvalidDraw);
    for (const auto& ch : r.channels) {
      o.csv->stream() << row_text(i, values, r, ch) << '\n';
      if (o.mat) o.mat->add(i, values, r, ch);
    }
  }
  o.stopped_count += stopped;
  if (!results.empty() && results.front().status.reason == sim::StopReason::kInvalidDraw &&
      o.invalid_count++ == 0) {
    o.first_invalid = i;
    o.first_invalid_why = results.front().status.message;
  }
  std::size_t group = 0;
  for (const auto& r : results)
    for (const auto& ch : r.channels) o.report->add(group++, r.status, ch.metrics);
  if (i % draws_ == draws_ - 1)
    o.report->end_point(std::vector<double>(values.begin(), values.begin() + axes_.size()));
  o.emitted = i + 1;
}

// sweep.csv, .mat, the statistics, --trace-run, the figures and summary.md, published.
int Sweep::finish(Outputs& o) {
  if (const std::string error = o.csv->write_error(); !error.empty())
    return fail(opt_,
                "sweep: %s; stopped after %ld of %ld runs, nothing published (%s is as it "
                "was)\n",
                error.c_str(), o.emitted, total_, opt_.out_dir.c_str());
  o.csv->commit();
  if (o.mat) {
    // sweep.csv holds every result: a .mat that cannot be written costs itself only.
    try {
      report::write_table_mat(o.out_dir / "sweep.mat", o.mat->table(), nominal_.name);
    } catch (const std::exception& e) {
      std::error_code ec;
      std::filesystem::remove(o.out_dir / "sweep.mat", ec);
      std::fprintf(stderr, "sweep: sweep.mat not written: %s; sweep.csv and the rest are written\n",
                   e.what());
      o.ok = false;
    }
  }
  o.report->commit();

  if (opt_.trace_run >= 0) {
    const auto run_dir = o.out_dir / ("run-" + std::to_string(opt_.trace_run));
    std::string why;
    if (const auto sc = load_run(opt_.trace_run, why)) {
      o.ok = run::run_scenario(*sc, {run_dir, opt_.figures, opt_.quiet, 1}).ok && o.ok;
    } else {
      std::fprintf(stderr, "sweep: --trace-run %ld: the run's draw is invalid: %s\n",
                   opt_.trace_run, why.c_str());
      o.ok = false;
    }
  }

  std::vector<std::string> figures;
  if (opt_.figures) {
    std::string message;
    bool drawn = true;
    figures = o.report->draw_figures(message, drawn);
    o.ok = o.ok && drawn;
    for (std::size_t start = 0; start < message.size();) {
      const std::size_t end = std::min(message.find('\n', start), message.size());
      std::fprintf(stderr, "sweep: %s\n", message.substr(start, end - start).c_str());
      start = end + 1;
    }
  }
  o.report->write_summary(figures);
  o.dir->publish();
  if (o.stopped_count > 0)
    std::fprintf(stderr,
                 "sweep: %ld of %ld runs stopped early (completed = false in sweep.csv; counts "
                 "and reasons by controller in summary.md and stats.json)\n",
                 o.stopped_count, total_);
  if (o.invalid_count > 0)
    std::fprintf(stderr,
                 "sweep: %ld of %ld runs drew a value outside its key's allowed range "
                 "(completed = false, reason = %s in sweep.csv); the first, run %ld: %s\n",
                 o.invalid_count, total_, sim::reason_key(sim::StopReason::kInvalidDraw),
                 o.first_invalid, o.first_invalid_why.c_str());
  if (!opt_.quiet)
    std::fprintf(stderr, "sweep: %ld runs, results in %s\n", total_,
                 (opt_.out_dir / "sweep.csv").c_str());
  return o.ok ? 0 : 1;
}

}  // namespace

int run(const SweepOptions& opt) {
  Sweep sweep(opt);
  if (const int code = sweep.prepare()) return code;
  return sweep.execute();
}

}  // namespace adrcsm::sweep
