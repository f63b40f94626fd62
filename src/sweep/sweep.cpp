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
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string text(static_cast<std::size_t>(std::max(n, 0)) + 1, '\0');
  std::vsnprintf(text.data(), text.size(), format, again);
  va_end(again);
  text.resize(static_cast<std::size_t>(std::max(n, 0)));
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

}  // namespace

int run(const SweepOptions& opt) {
  std::vector<Axis> axes;
  std::vector<Vary> varies;
  std::vector<std::string> metrics;
  try {
    for (const auto& g : opt.grids) axes.push_back(parse_grid(g));
    for (const auto& v : opt.varies) varies.push_back(parse_vary(v));
    metrics = sweep_metrics(opt.metrics);
  } catch (const std::exception& e) {
    return fail(opt, "sweep: %s\n", scenario::one_line(e.what()).c_str());
  }
  if (axes.empty() && varies.empty()) {
    return fail(opt, "sweep: nothing to sweep; give --grid and/or --samples with --vary\n");
  }
  if (!varies.empty() && opt.samples < 1) {
    return fail(opt, "sweep: --vary needs --samples N with N >= 1\n");
  }
  if (opt.samples > 0 && varies.empty()) {
    return fail(opt, "sweep: --samples needs at least one --vary\n");
  }

  // The runs: every grid point (first axis slowest) times the Monte Carlo draws.
  const long draws = std::max(1L, opt.samples);
  long total = 0;
  try {
    std::vector<long> counts;
    for (const auto& a : axes) counts.push_back(static_cast<long>(a.values.size()));
    total = count_runs(counts, opt.samples);
  } catch (const BadSpec& e) {
    return fail(opt, "sweep: %s\n", e.what());
  }
  // The file, read once, with the --set overrides alone: its errors are no run's.
  std::optional<scenario::ScenarioFile> file;
  scenario::Scenario nominal;
  try {
    file.emplace(opt.scenario);
    nominal = file->load(opt.sets);
  } catch (const scenario::ScenarioError& e) {
    return fail(opt, "sweep: %s\n", e.what());
  }
  if (nominal.reaching) {
    return fail(opt, "sweep: %s is a [reaching] scenario; sweep runs closed loops\n",
                opt.scenario.c_str());
  }
  // Every swept key must be one a run reads, or every run is the nominal one.
  {
    struct Swept {
      std::string key, spec;
      double probe;  // a value to load it with
    };
    std::vector<Swept> swept;
    for (std::size_t a = 0; a < axes.size(); ++a)
      swept.push_back({axes[a].key, "--grid " + opt.grids[a], axes[a].values.front()});
    for (std::size_t v = 0; v < varies.size(); ++v)
      swept.push_back({varies[v].key, "--vary " + opt.varies[v],
                       varies[v].normal ? varies[v].a : 0.5 * (varies[v].a + varies[v].b)});
    for (std::size_t k = 0; k < swept.size(); ++k) {
      const Swept& w = swept[k];
      std::string problem;
      for (std::size_t j = 0; j < k && problem.empty(); ++j)
        if (swept[j].key == w.key) problem = w.key + " is swept already by " + swept[j].spec;
      if (problem.empty()) problem = swept_key_problem(*file, nominal, opt.sets, w.key, w.probe);
      if (!problem.empty()) {
        return fail(opt, "sweep: %s: %s\n", scenario::one_line(w.spec).c_str(), problem.c_str());
      }
    }
  }
  // Which controllers run: --controllers, else the one whose keys every swept key is, else
  // all. A controller left out runs no more than it would show.
  {
    std::vector<std::string> swept_specs, owners;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      swept_specs.push_back("--grid " + opt.grids[a]);
      owners.push_back(controller_of(axes[a].key, nominal.controllers));
    }
    for (std::size_t v = 0; v < varies.size(); ++v) {
      swept_specs.push_back("--vary " + opt.varies[v]);
      owners.push_back(controller_of(varies[v].key, nominal.controllers));
    }
    std::vector<std::string> all_names;
    for (const auto& c : nominal.controllers) all_names.push_back(c.name);
    std::vector<std::string> running;
    if (!opt.controllers.empty()) {
      running = split_names(opt.controllers);
      for (const auto& name : running)
        if (std::find(all_names.begin(), all_names.end(), name) == all_names.end()) {
          return fail(opt,
                      "sweep: --controllers: no controller named \"%s\"; the scenario has: %s\n",
                      name.c_str(), scenario::join(all_names).c_str());
        }
      for (std::size_t k = 0; k < owners.size(); ++k)
        if (!owners[k].empty() &&
            std::find(running.begin(), running.end(), owners[k]) == running.end()) {
          return fail(opt, "sweep: %s: sweeps a key of %s, which --controllers leaves out\n",
                      scenario::one_line(swept_specs[k]).c_str(), owners[k].c_str());
        }
    } else if (!owners.empty() && !owners[0].empty() &&
               std::all_of(owners.begin(), owners.end(),
                           [&](const std::string& o) { return o == owners[0]; })) {
      running = {owners[0]};
      if (!opt.quiet && all_names.size() > 1)
        std::fprintf(stderr,
                     "sweep: every swept key is %s's: runs %s only (--controllers names more)\n",
                     owners[0].c_str(), owners[0].c_str());
    } else {
      running = all_names;
    }
    // In the scenario's order, whatever the order of --controllers.
    std::erase_if(nominal.controllers, [&](const scenario::ControllerSpec& c) {
      return std::find(running.begin(), running.end(), c.name) == running.end();
    });
  }
  std::vector<std::string> running_names;
  for (const auto& c : nominal.controllers) running_names.push_back(c.name);
  auto keep_running = [&](scenario::Scenario sc) {
    std::erase_if(sc.controllers, [&](const scenario::ControllerSpec& c) {
      return std::find(running_names.begin(), running_names.end(), c.name) == running_names.end();
    });
    return sc;
  };
  if (opt.trace_run >= total) {
    return fail(opt, "sweep: --trace-run %ld: there are runs 0 to %ld\n", opt.trace_run, total - 1);
  }
  std::vector<std::string> columns;
  for (const auto& a : axes) columns.push_back(a.key);
  for (const auto& v : varies) columns.push_back(v.key);
  // Run i's values (grid axes, then the draws) and its overrides, computed when needed: a
  // sweep keeps no per-run scenario, so its memory before the runs does not grow with them.
  auto run_values = [&](long i) {
    long rest = i / draws;
    std::vector<double> row(axes.size());
    for (std::size_t a = axes.size(); a-- > 0;) {
      const long n = static_cast<long>(axes[a].values.size());
      row[a] = axes[a].values[rest % n];
      rest /= n;
    }
    sim::SplitMix64 s = sim::stream_for(opt.seed, static_cast<std::uint64_t>(i));
    for (const auto& v : varies) row.push_back(draw(v, s));
    return row;
  };
  auto run_overrides = [&](long i, std::size_t keep) {
    const std::vector<double> row = run_values(i);
    std::vector<std::string> sets = opt.sets;
    for (std::size_t c = 0; c < keep; ++c) sets.push_back(columns[c] + "=" + value_text(row[c]));
    return sets;
  };
  // A grid value or a --set is chosen: one outside its key's range refuses the sweep before
  // anything runs (each grid point is loaded once here, then dropped). A random draw outside
  // it fails that run alone (completed = false, reason = invalid-draw).
  for (long i = 0; i < total; i += draws) {
    try {
      file->load(run_overrides(i, axes.size()));
    } catch (const scenario::ScenarioError& e) {
      const std::vector<double> row = run_values(i);
      std::string which;
      for (std::size_t c = 0; c < axes.size(); ++c)
        which += (which.empty() ? "" : ", ") + columns[c] + " = " + value_text(row[c]);
      return fail(opt, "sweep: run %ld (%s): %s\n", i, which.c_str(), e.what());
    }
  }
  // The result of a run whose draw was invalid: every controller and channel, no metrics.
  auto invalid_result = [&](const std::string& why) {
    std::vector<report::ControllerResult> rows;
    const auto plant = scenario::make_plant(nominal.plant);
    for (const auto& c : nominal.controllers) {
      report::ControllerResult r;
      r.name = c.name;
      r.status.reason = sim::StopReason::kInvalidDraw;
      r.status.message = why;
      for (int ch = 0; ch < plant->channels(); ++ch)
        r.channels.push_back({plant->channel_name(ch), {}});
      rows.push_back(std::move(r));
    }
    return rows;
  };
  // Run i's scenario, or the first line of why its draw is invalid.
  auto load_run = [&](long i, std::string& why) -> std::optional<scenario::Scenario> {
    try {
      scenario::Scenario sc = keep_running(file->load(run_overrides(i, columns.size())));
      // A Monte Carlo run draws its own noise; a grid point keeps the scenario's (every point
      // is then compared under the same noise, and is what adrcsm run --set gives).
      if (opt.samples > 0)
        sc.simulation.seed =
            sim::run_noise_seed(sc.simulation.seed, opt.seed, static_cast<std::uint64_t>(i));
      return sc;
    } catch (const scenario::ScenarioError& e) {
      const std::string text = e.what();
      why = text.substr(0, text.find('\n'));
      return std::nullopt;
    }
  };

  // Rank 0 writes; rows go out block by block as run_each() delivers them in index order,
  // so the sweep's memory does not grow with its runs.
  const bool writer = mpi_rank() == 0;
  std::optional<report::OutputDir> dir;
  if (writer) dir.emplace(opt.out_dir);
  const std::filesystem::path out_dir = writer ? dir->path() : std::filesystem::path();
  const auto& metric_list = report::metric_names();
  auto header = [&] {
    std::string h = "run";
    for (const auto& c : columns) h += "," + c;
    h += ",controller,channel,completed,reason";
    for (const auto& m : metric_list) h += "," + m;
    return h;
  };
  auto row_text = [&](long i, const std::vector<double>& values, const report::ControllerResult& r,
                      const report::ChannelMetrics& ch) {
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
  };
  std::optional<report::OutputFile> csv;
  std::optional<SweepTable> mat;  // --format csv,mat: sweep.mat
  if (writer && opt.mat) mat.emplace(columns, metric_list);
  // The statistics per grid point: the groups are the running controllers' channels, in
  // the order of a run's results.
  std::optional<SweepReport> report;
  if (writer) {
    csv.emplace(out_dir / "sweep.csv");
    csv->stream() << header() << '\n';
    SweepDesign design;
    design.scenario = nominal.name;
    design.varies = opt.varies;
    design.samples = opt.samples;
    design.seed = opt.seed;
    design.runs = total;
    design.metrics = metrics;
    design.plot = nominal.plot;
    design.log = opt.log;
    for (const auto& a : axes) {
      design.axis_keys.push_back(a.key);
      design.axis_values.push_back(a.values);
    }
    const auto plant = scenario::make_plant(nominal.plant);
    for (const auto& c : nominal.controllers)
      for (int ch = 0; ch < plant->channels(); ++ch) {
        const std::string channel = plant->channels() > 1 ? plant->channel_name(ch) : "";
        design.groups.push_back(channel.empty() ? c.name : c.name + " (" + channel + ")");
        design.group_stems.push_back(channel.empty() ? c.name : c.name + "-" + channel);
        design.group_names.push_back(c.name);
        design.group_channels.push_back(channel);
      }
    report.emplace(out_dir, std::move(design));
  }

  bool ok = true;
  long invalid_count = 0, first_invalid = -1, stopped_count = 0, emitted = 0;
  constexpr long kBlock = 1024;  // runs between the checks of the output (run_each)
  std::string first_invalid_why;
  SweepProgress progress(total, opt.quiet);
  const bool wrote = run_each(
      total, opt.jobs,
      [&](long i) {
        std::string why;
        const auto sc = load_run(i, why);
        auto r = sc ? run::simulate_scenario(*sc, nullptr, 1, true) : invalid_result(why);
        progress.done_one();
        return r;
      },
      [&](long i, RunResults& results) {
        const std::vector<double> values = run_values(i);
        bool stopped = false;
        for (const auto& r : results) {
          ok = ok && r.status.ok();
          stopped = stopped || (!r.status.ok() && r.status.reason != sim::StopReason::kInvalidDraw);
          for (const auto& ch : r.channels) {
            csv->stream() << row_text(i, values, r, ch) << '\n';
            if (mat) mat->add(i, values, r, ch);
          }
        }
        stopped_count += stopped;
        if (!results.empty() && results.front().status.reason == sim::StopReason::kInvalidDraw &&
            invalid_count++ == 0) {
          first_invalid = i;
          first_invalid_why = results.front().status.message;
        }
        std::size_t group = 0;
        for (const auto& r : results)
          for (const auto& ch : r.channels) report->add(group++, r.status, ch.metrics);
        if (i % draws == draws - 1)
          report->end_point(std::vector<double>(values.begin(), values.begin() + axes.size()));
        emitted = i + 1;
      },
      kBlock,
      // A write to sweep.csv failed (the disk is full): the runs end at the next block.
      [&] { return writer && !csv->write_error().empty(); });
  progress.end();
  if (!wrote) return 0;  // a worker rank: rank 0 writes
  if (const std::string error = csv->write_error(); !error.empty())
    return fail(opt,
                "sweep: %s; stopped after %ld of %ld runs, nothing published (%s is as it "
                "was)\n",
                error.c_str(), emitted, total, opt.out_dir.c_str());
  csv->commit();
  if (mat) {
    // sweep.csv holds every result: a .mat that cannot be written costs itself only.
    try {
      report::write_table_mat(out_dir / "sweep.mat", mat->table(), nominal.name);
    } catch (const std::exception& e) {
      std::error_code ec;
      std::filesystem::remove(out_dir / "sweep.mat", ec);
      std::fprintf(stderr, "sweep: sweep.mat not written: %s; sweep.csv and the rest are written\n",
                   e.what());
      ok = false;
    }
  }
  report->commit();

  if (opt.trace_run >= 0) {
    const auto run_dir = out_dir / ("run-" + std::to_string(opt.trace_run));
    std::string why;
    if (const auto sc = load_run(opt.trace_run, why)) {
      ok = run::run_scenario(*sc, {run_dir, opt.figures, opt.quiet, 1}).ok && ok;
    } else {
      std::fprintf(stderr, "sweep: --trace-run %ld: the run's draw is invalid: %s\n", opt.trace_run,
                   why.c_str());
      ok = false;
    }
  }

  std::vector<std::string> figures;
  if (opt.figures) {
    std::string message;
    bool drawn = true;
    figures = report->draw_figures(message, drawn);
    ok = ok && drawn;
    for (std::size_t start = 0; start < message.size();) {
      const std::size_t end = std::min(message.find('\n', start), message.size());
      std::fprintf(stderr, "sweep: %s\n", message.substr(start, end - start).c_str());
      start = end + 1;
    }
  }
  report->write_summary(figures);
  dir->publish();
  if (stopped_count > 0)
    std::fprintf(stderr,
                 "sweep: %ld of %ld runs stopped early (completed = false in sweep.csv; counts "
                 "and reasons by controller in summary.md and stats.json)\n",
                 stopped_count, total);
  if (invalid_count > 0)
    std::fprintf(stderr,
                 "sweep: %ld of %ld runs drew a value outside its key's allowed range "
                 "(completed = false, reason = %s in sweep.csv); the first, run %ld: %s\n",
                 invalid_count, total, sim::reason_key(sim::StopReason::kInvalidDraw),
                 first_invalid, first_invalid_why.c_str());
  if (!opt.quiet)
    std::fprintf(stderr, "sweep: %ld runs, results in %s\n", total,
                 (opt.out_dir / "sweep.csv").c_str());
  return ok ? 0 : 1;
}

}  // namespace adrcsm::sweep
