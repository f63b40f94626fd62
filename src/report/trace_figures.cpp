// adrcsm report: the standard figures of a scenario's traces (draw_trace_figures).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "figure_support.hpp"
#include "figures.hpp"

namespace adrcsm::report {

namespace fs = std::filesystem;
using namespace detail;

namespace {

// The columns every trace needs; y_meas too where the figures show what the sensors read.
std::string check_columns(CsvCache& cache, const std::vector<TraceSeries>& traces, bool measured) {
  for (const TraceSeries& t : traces) {
    const CsvInfo& info = csv_info(cache, t.csv);
    if (!info.error.empty()) return info.error;
    for (const char* column : {"t", "x1", "xd", "e1", "e2", "u", "e3_hat", "e3"})
      if (!info.find(column)) return missing_column(info, t.csv, column);
    if (measured && !info.find("y_meas")) return missing_column(info, t.csv, "y_meas");
  }
  return {};
}

// The six figures of one set of traces, each a function of its own.
class TraceFigures {
 public:
  TraceFigures(const std::string& stem, const std::vector<TraceSeries>& traces,
               const TraceFigureOptions& options)
      : stem_(stem),
        traces_(traces),
        o_(options),
        time_(fmt::format("time t [{}]", options.time_unit)),
        e1_label_(fmt::format("e1 = xd - x1 [{}]", options.output_unit)) {}

  std::vector<LinePlot> plots() const { return {output(), e1(), e1_log(), u(), phase(), e3()}; }

 private:
  // One colour per trace in every figure: gnuplot's line type i + 1.
  static std::string colour(std::size_t i) { return fmt::format("lines lt {} lw 1.5", i + 1); }

  std::vector<Series> each(const std::string& x, const std::string& y,
                           const std::string& suffix) const {
    std::vector<Series> series;
    for (std::size_t i = 0; i < traces_.size(); ++i)
      series.push_back({.label = traces_[i].label + suffix,
                        .csv = traces_[i].csv,
                        .x_column = x,
                        .y_column = y,
                        .style = colour(i)});
    return series;
  }

  LinePlot figure(const char* suffix, const std::string& title, std::string x_label,
                  std::string y_label, std::vector<Series> series) const {
    return LinePlot{.name = stem_ + "-" + suffix,
                    .title = stem_ + ": " + title,
                    .x_label = std::move(x_label),
                    .y_label = std::move(y_label),
                    .series = std::move(series)};
  }

  LinePlot output() const {
    // The reference first and dashed, under the outputs that track it.
    std::vector<Series> outputs{{.label = "reference xd",
                                 .csv = traces_.front().csv,
                                 .x_column = "t",
                                 .y_column = "xd",
                                 .style = "lines lc rgb 'black' dt 2 lw 2.5"}};
    // What the sensors read, thin and grey behind the truth it measures.
    if (o_.measured)
      for (Series& s : each("t", "y_meas", ": measured y")) {
        s.style = "lines lc rgb 'gray70' lw 1";
        outputs.push_back(std::move(s));
      }
    for (Series& s : each("t", "x1", "")) outputs.push_back(std::move(s));
    LinePlot plot = figure(
        "output",
        o_.measured ? "output x1, measured y and reference xd" : "output x1 and reference xd",
        time_, fmt::format("{} [{}]", o_.measured ? "x1, y, xd" : "x1, xd", o_.output_unit),
        std::move(outputs));
    if (o_.zoom_from < o_.zoom_to) {
      plot.panels = {
          {.title = "the whole run"},
          {.title = fmt::format("t = {:.4g} to {:.4g} {}{}", o_.zoom_from, o_.zoom_to, o_.time_unit,
                                o_.zoom_note.empty() ? "" : ", " + o_.zoom_note),
           .from = o_.zoom_from,
           .to = o_.zoom_to,
           .key = false}};
    }
    return plot;
  }

  LinePlot e1() const {
    return figure("e1", "tracking error e1 = xd - x1", time_, e1_label_, each("t", "e1", ""));
  }

  LinePlot e1_log() const {
    LinePlot plot = figure("e1-log", "|e1| on a log scale", time_,
                           fmt::format("|e1| [{}]", o_.output_unit), each("t", "e1", ""));
    for (Series& s : plot.series) s.absolute = true;
    plot.log_y = true;
    // The band on the log scale only: on the linear one it would set the y range.
    if (std::isfinite(o_.band) && o_.band > 0.0)
      plot.extra_gnuplot = {
          fmt::format("{:.17g} with lines lc rgb 'gray40' dt 3 lw 1.5 title {} noenhanced", o_.band,
                      quote(fmt::format("band {:.3g} of settling_time", o_.band)))};
    return plot;
  }

  // One panel per trace: a chattering command fills a band that would hide the others.
  LinePlot u() const {
    LinePlot plot = figure("u", "control input u (a chattering command is a band)", time_,
                           fmt::format("u [{}]", o_.input_unit), each("t", "u", ""));
    for (std::size_t i = 0; i < traces_.size() && traces_.size() > 1; ++i)
      plot.panels.push_back({.title = traces_[i].label, .series = {i}, .key = false});
    return plot;
  }

  LinePlot phase() const {
    LinePlot plot = figure("phase", "phase plane and sliding line e2 = -c1 e1", e1_label_,
                           fmt::format("e2 = xd' - x1' [{} / {}]", o_.output_unit, o_.time_unit),
                           each("e1", "e2", ""));
    plot.bin_column = "t";
    std::vector<double> slopes;
    for (const TraceSeries& t : traces_) {
      if (std::find(slopes.begin(), slopes.end(), t.c1) != slopes.end()) continue;
      slopes.push_back(t.c1);
      plot.extra_gnuplot.push_back(
          fmt::format("-({:.17g})*x with lines dt 2 lw 1.5 title {} noenhanced", t.c1,
                      quote(fmt::format("sliding line c1 = {:g}", t.c1))));
    }
    return plot;
  }

  // What each observer estimates is e3 + (b0 - b) u (docs/maths.md): with b0 != b that
  // differs from the true e3 by the gain mismatch, not by an observer error.
  LinePlot e3() const {
    LinePlot plot = figure("e3", "e3_hat against what each observer estimates, and the true e3",
                           time_, fmt::format("e3 [{} / {}^2]", o_.output_unit, o_.time_unit), {});
    for (std::size_t i = 0; i < traces_.size(); ++i) {
      const TraceSeries& t = traces_[i];
      plot.series.push_back({.label = t.label + ": " + t.estimate,
                             .csv = t.csv,
                             .x_column = "t",
                             .y_column = "e3_hat",
                             .style = colour(i)});
      const bool gap = t.estimates_with_gain_gap && t.b0_minus_b != 0.0;
      if (gap && std::isfinite(t.b0_minus_b)) {
        plot.series.push_back(
            {.label = fmt::format("{}: e3 + (b0 - b) u, b0 - b = {:g}: what it estimates", t.label,
                                  t.b0_minus_b),
             .csv = t.csv,
             .x_column = "t",
             .y_column = "e3",
             .style = fmt::format("lines lt {} dt 2 lw 1.5", i + 1),
             .plus = {{"u", t.b0_minus_b}}});
      }
      plot.series.push_back({.label = t.label + (t.estimates_with_gain_gap && !gap
                                                     ? ": true e3 (what it estimates: b0 = b)"
                                                     : ": true e3"),
                             .csv = t.csv,
                             .x_column = "t",
                             .y_column = "e3",
                             .style = fmt::format("lines lt {} dt 3 lw 1.5", i + 1)});
    }
    // The key lists every series, one a line below the plot: make room for it.
    if (plot.series.size() > 6) plot.height = 500 + 20 * static_cast<int>(plot.series.size() - 6);
    return plot;
  }

  const std::string& stem_;
  const std::vector<TraceSeries>& traces_;
  const TraceFigureOptions& o_;
  const std::string time_, e1_label_;
};

}  // namespace

FigureResult draw_trace_figures(const fs::path& out_dir, const std::string& stem,
                                const std::vector<TraceSeries>& traces,
                                const TraceFigureOptions& options) {
  if (traces.empty()) return failure(fmt::format("no traces for figures '{}'", stem));
  CsvCache cache;
  if (const std::string problem = check_columns(cache, traces, options.measured); !problem.empty())
    return failure(problem);
  FigureResult all;
  for (const LinePlot& plot : TraceFigures(stem, traces, options).plots()) {
    FigureResult r = draw_cached(out_dir, plot, cache);
    all.files.insert(all.files.end(), r.files.begin(), r.files.end());
    if (!r.message.empty())
      all.message += fmt::format("{}{}: {}", all.message.empty() ? "" : "\n", plot.name, r.message);
    if (!r.ok) {
      all.ok = false;
      break;
    }
  }
  return all;
}

}  // namespace adrcsm::report
