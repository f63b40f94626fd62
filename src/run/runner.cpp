#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "progress.hpp"
#include "report/figures.hpp"
#include "report/mat.hpp"
#include "run.hpp"
#include "runner_parts.hpp"

namespace adrcsm::run {
namespace {

// A progress line on stderr, shown only once a run has taken more than a second, and only
// on a terminal (progress_wanted()).
class Progress {
 public:
  Progress(std::string label, bool quiet)
      : label_(std::move(label)), quiet_(quiet || !progress_wanted()) {}
  ~Progress() {
    if (shown_) std::fprintf(stderr, "\r%s: done%*s\n", label_.c_str(), 10, "");
  }
  void operator()(double fraction) {
    if (quiet_) return;
    const auto elapsed = std::chrono::steady_clock::now() - start_;
    if (!shown_ && elapsed < progress_delay()) return;
    shown_ = true;
    std::fprintf(stderr, "\r%s: %3.0f%%", label_.c_str(), 100.0 * fraction);
    std::fflush(stderr);
  }

 private:
  std::string label_;
  bool quiet_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

std::string trace_name(const std::string& controller, const std::string& channel) {
  return "trace-" + controller + (channel.empty() ? "" : "-" + channel) + ".csv";
}

}  // namespace

void detail::add_figures(const scenario::Scenario& sc, const report::FigureResult& fig,
                         RunOutcome& out) {
  for (const auto& f : fig.files) out.figures.push_back(f.filename().string());
  if (fig.ok) return;
  out.ok = false;
  out.figure_message = fig.message;
  std::fprintf(stderr, "%s: figures: %s\n", sc.name.c_str(), fig.message.c_str());
}

std::vector<report::ControllerResult> simulate_scenario(const scenario::Scenario& sc,
                                                        const std::filesystem::path* trace_dir,
                                                        long decimate, bool quiet,
                                                        const ScenarioRowSink& rows) {
  std::vector<report::ControllerResult> results;
  const auto reference = scenario::make_reference(sc.reference);
  const long n = sim::sample_count(sc.simulation);
  const double end_time = static_cast<double>(n - 1) * sc.simulation.sample_time;
  // The band of settling_time and first_entry_time: one pass over the reference, once for
  // every controller (none when metrics.band is set).
  const double band =
      std::isnan(sc.metrics.band)
          ? sim::metrics_band(sc.metrics, sim::reference_peak_to_peak(sc.reference, *reference, n,
                                                                      sc.simulation.sample_time))
          : sc.metrics.band;
  for (std::size_t index = 0; index < sc.controllers.size(); ++index) {
    const scenario::ControllerSpec& spec = sc.controllers[index];
    auto plant = scenario::make_plant(sc);
    const auto io = scenario::make_instruments(sc, *plant);
    const int nc = plant->channels();
    const auto owned = scenario::make_controllers(spec, *plant);
    std::vector<sim::AnyController*> controllers;
    for (const auto& c : owned) controllers.push_back(c.get());
    std::vector<std::unique_ptr<report::TraceWriter>> traces;
    std::vector<sim::MetricsAccumulator> metrics;
    for (int c = 0; c < nc; ++c) {
      if (trace_dir)
        traces.push_back(std::make_unique<report::TraceWriter>(
            *trace_dir / trace_name(spec.name, plant->channel_name(c)), decimate));
      metrics.emplace_back(sc.metrics, sc.simulation.sample_time, end_time, band);
    }
    Progress progress(sc.name + " / " + spec.name, quiet);
    sim::SimConfig config = sc.simulation;
    // Metrics alone never read the true e3.
    config.record_e3 = trace_dir != nullptr || static_cast<bool>(rows);
    const sim::SimStatus status = sim::simulate(
        *plant, *reference, controllers, config,
        [&](int c, const sim::TraceRow& row) {
          if (trace_dir) traces[c]->write(row);
          if (rows) rows(index, c, row);
          metrics[c].add(row.t, row.e1, row.s, row.u);
        },
        [&](double f) { progress(f); }, io.get());
    report::ControllerResult result{spec.name,
                                    sim::config_key(spec.law),
                                    sim::config_key(spec.observer),
                                    {},
                                    status,
                                    spec.sampled,
                                    band,
                                    sc.metrics.reaching_tolerance};
    for (int c = 0; c < nc; ++c) {
      if (trace_dir) traces[c]->commit();  // also after an early stop: what was computed is kept
      sim::Metrics m = metrics[c].finish();
      if (!status.ok()) {
        // The steady window lies at the planned end of the run, which was not reached, and
        // whether |e1| stays in the band after the stop is not known; nor is the band of s
        // that reaching_level is measured from.
        m.steady_error = m.settling_time = m.reaching_level = m.reaching_time =
            std::numeric_limits<double>::quiet_NaN();
      }
      result.channels.push_back({plant->channel_name(c), m});
    }
    results.push_back(std::move(result));
  }
  return results;
}

namespace {

// The output figure's second panel: for a sine, 2 % of a period either side of its last
// extreme in the run, where xd is flat and a small error shows; else the last fifth of the
// run.
struct Zoom {
  double from, to;
  std::string note;
};
Zoom zoom_window(const scenario::Scenario& sc) {
  const double end =
      static_cast<double>(sim::sample_count(sc.simulation) - 1) * sc.simulation.sample_time;
  if (const auto* sine = std::get_if<sim::SineParams>(&sc.reference);
      sine && sine->omega != 0.0 && sine->amplitude != 0.0) {
    // Extremes where omega t + phase = pi/2 + k pi: the latest whose window fits the run,
    // among the k next to the one at t = end - half (either sign of omega).
    const double w = sine->omega, half = 0.02 * 2.0 * std::numbers::pi / std::abs(w);
    const double k0 = std::floor(((end - half) * w + sine->phase) / std::numbers::pi - 0.5);
    double best = -1.0;
    for (double k = k0 - 2; k <= k0 + 2; ++k) {
      const double t = ((k + 0.5) * std::numbers::pi - sine->phase) / w;
      if (t - half >= 0.0 && t + half <= end) best = std::max(best, t);
    }
    if (best >= 0.0) return {best - half, best + half, "around the last extreme of xd"};
  }
  return {0.8 * end, end, "the last fifth of the run"};
}

// The .mat traces, a file a controller and channel, from the columns held in memory (at()
// makes an empty trace of a run that stopped before its first row).
void write_mat_traces(const scenario::Scenario& sc, const RunOptions& opt, const RunOutcome& out,
                      sim::ScenarioTraces& mat_traces) {
  for (std::size_t i = 0; i < out.results.size(); ++i) {
    const report::ControllerResult& r = out.results[i];
    for (std::size_t c = 0; c < r.channels.size(); ++c) {
      const std::string& channel = r.channels[c].channel;
      std::filesystem::path file = opt.out_dir / trace_name(r.name, channel);
      file.replace_extension(".mat");
      report::write_trace_mat(file, mat_traces.at(i, c), r.channels[c].metrics, sc.name,
                              channel.empty() ? r.name : r.name + " (" + channel + ")");
    }
  }
}

// The scenario's [band] and [noise] studies, with their figures.
void run_studies(const scenario::Scenario& sc, const RunOptions& opt, RunOutcome& out) {
  out.band_study = band_study(sc);
  {
    std::vector<std::filesystem::path> files;
    std::string message;
    write_band_study(opt.out_dir, sc, out.band_study, opt.figures, files, message);
    detail::add_figures(sc, {message.empty(), message, files}, out);
  }
  out.noise_study = noise_study(sc);
  {
    std::vector<std::filesystem::path> files;
    std::string message;
    write_noise_study(opt.out_dir, sc, out.noise_study, opt.figures, files, message);
    detail::add_figures(sc, {message.empty(), message, files}, out);
  }
}

// The figures of the traces, a set for each channel of the plant.
void draw_traces(const scenario::Scenario& sc, const RunOptions& opt, RunOutcome& out) {
  auto plant = scenario::make_plant(sc.plant);
  const Zoom zoom = zoom_window(sc);
  report::TraceFigureOptions fo{.output_unit = sc.plot.output_unit,
                                .input_unit = sc.plot.input_unit,
                                .time_unit = sc.plot.time_unit,
                                .band = out.results.empty() ? NAN : out.results.front().band,
                                .zoom_from = zoom.from,
                                .zoom_to = zoom.to,
                                .zoom_note = zoom.note,
                                .measured = sc.instruments.senses_y()};
  for (int c = 0; c < plant->channels(); ++c) {
    std::vector<report::TraceSeries> series;
    for (const auto& spec : sc.controllers) {
      // The b0 this channel's controller uses, against the b the plant's true e3 is defined
      // with (its nominal_b: docs/joint_pair.md).
      const double b0 = scenario::channel_b0(spec, *plant, c);
      const sim::EstimateWords words = sim::estimate_words(spec.observer);
      series.push_back({spec.name, opt.out_dir / trace_name(spec.name, plant->channel_name(c)),
                        spec.params.c1, words.text, words.with_gain_gap, b0 - plant->nominal_b(c)});
    }
    const std::string channel = plant->channel_name(c);
    const std::string stem = sc.name + (channel.empty() ? "" : "-" + channel);
    detail::add_figures(sc, report::draw_trace_figures(opt.out_dir, stem, series, fo), out);
  }
}

RunOutcome run_closed_loop(const scenario::Scenario& sc, const RunOptions& opt) {
  RunOutcome out;
  // .mat traces are whole columns: kept in memory, written after the run.
  sim::ScenarioTraces mat_traces(sc.controllers.size(), sim::sample_count(sc.simulation),
                                 opt.decimate);
  ScenarioRowSink rows;
  if (opt.mat)
    rows = [&](std::size_t controller, int channel, const sim::TraceRow& row) {
      mat_traces.add(controller, channel, row);
    };
  out.results =
      simulate_scenario(sc, opt.csv ? &opt.out_dir : nullptr, opt.decimate, opt.quiet, rows);
  if (opt.mat) write_mat_traces(sc, opt, out, mat_traces);
  for (const auto& r : out.results) {
    if (r.status.ok()) continue;
    out.ok = false;
    std::fprintf(stderr, "%s: controller %s: %s (trace and metrics up to then are written)\n",
                 sc.name.c_str(), r.name.c_str(), r.status.message.c_str());
  }
  run_studies(sc, opt, out);
  report::write_metrics_json(opt.out_dir / "metrics.json", sc.name, out.results);
  report::write_summary(opt.out_dir / "summary.md", sc.name, sc.description, out.results);
  if (opt.figures && !opt.csv) {
    // Not a failure: the run asked for .mat traces alone.
    out.figure_message = "no trace figures: they are drawn from the trace CSVs (--format csv)";
    if (!opt.quiet) std::fprintf(stderr, "%s: %s\n", sc.name.c_str(), out.figure_message.c_str());
  } else if (opt.figures) {
    draw_traces(sc, opt, out);
  }
  return out;
}

}  // namespace

RunOutcome run_scenario(const scenario::Scenario& sc, const RunOptions& opt) {
  report::OutputDir dir(opt.out_dir);
  RunOptions staged = opt;
  staged.out_dir = dir.path();
  RunOutcome out = sc.reaching ? detail::run_reaching(sc, staged) : run_closed_loop(sc, staged);
  dir.publish();
  return out;
}

}  // namespace adrcsm::run
