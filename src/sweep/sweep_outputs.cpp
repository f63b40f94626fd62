// adrcsm sweep: the runs of a prepared sweep, on threads and MPI ranks, and what rank 0
// writes as they arrive: sweep.csv (and .mat), the statistics, the figures and the summary.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "report/output_dir.hpp"
#include "run/progress.hpp"
#include "run/run.hpp"
#include "sweep/mat.hpp"
#include "sweep/the_sweep.hpp"

namespace adrcsm::sweep::detail {
namespace {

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
  const auto& channels = nominal_.channel_names;
  for (const auto& c : nominal_.controllers)
    for (const std::string& name : channels) {
      const std::string channel = channels.size() > 1 ? name : "";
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
    return fail(
        "%s; stopped after %ld of %ld runs, nothing published (%s is as it "
        "was)",
        error.c_str(), o.emitted, total_, opt_.out_dir.c_str());
  o.csv->commit();
  if (o.mat) {
    // sweep.csv holds every result: a .mat that cannot be written costs itself only.
    try {
      report::write_table_mat(o.out_dir / "sweep.mat", o.mat->table(), nominal_.name);
    } catch (const std::exception& e) {
      std::error_code ec;
      std::filesystem::remove(o.out_dir / "sweep.mat", ec);
      warn("sweep.mat not written: %s; sweep.csv and the rest are written", e.what());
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
      warn("--trace-run %ld: the run's draw is invalid: %s", opt_.trace_run, why.c_str());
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
      warn("%s", message.substr(start, end - start).c_str());
      start = end + 1;
    }
  }
  o.report->write_summary(figures);
  o.dir->publish();
  if (o.stopped_count > 0)
    warn(
        "%ld of %ld runs stopped early (completed = false in sweep.csv; counts and reasons by "
        "controller in summary.md and stats.json)",
        o.stopped_count, total_);
  if (o.invalid_count > 0)
    warn(
        "%ld of %ld runs drew a value outside its key's allowed range (completed = false, "
        "reason = %s in sweep.csv); the first, run %ld: %s",
        o.invalid_count, total_, sim::reason_key(sim::StopReason::kInvalidDraw), o.first_invalid,
        o.first_invalid_why.c_str());
  if (!opt_.quiet)
    std::fprintf(stderr, "sweep: %ld runs, results in %s\n", total_,
                 (opt_.out_dir / "sweep.csv").c_str());
  return o.ok ? 0 : 1;
}

}  // namespace adrcsm::sweep::detail
