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

namespace {}  // namespace

FigureResult draw_trace_figures(const fs::path& out_dir, const std::string& stem,
                                const std::vector<TraceSeries>& traces,
                                const TraceFigureOptions& options) {
  if (traces.empty()) return failure(fmt::format("no traces for figures '{}'", stem));
  CsvCache cache;
  for (const TraceSeries& t : traces) {
    const CsvInfo& info = csv_info(cache, t.csv);
    if (!info.error.empty()) return failure(info.error);
    for (const char* column : {"t", "x1", "xd", "e1", "e2", "u", "e3_hat", "e3"})
      if (!info.find(column)) return failure(missing_column(info, t.csv, column));
    if (options.measured && !info.find("y_meas"))
      return failure(missing_column(info, t.csv, "y_meas"));
  }
  // One colour per trace in every figure: gnuplot's line type i + 1.
  const auto colour = [](std::size_t i) { return fmt::format("lines lt {} lw 1.5", i + 1); };
  const auto each = [&](const std::string& x, const std::string& y, const std::string& suffix) {
    std::vector<Series> series;
    for (std::size_t i = 0; i < traces.size(); ++i)
      series.push_back({.label = traces[i].label + suffix,
                        .csv = traces[i].csv,
                        .x_column = x,
                        .y_column = y,
                        .style = colour(i)});
    return series;
  };
  const auto figure = [&](const char* suffix, const std::string& title, std::string x_label,
                          std::string y_label, std::vector<Series> series) {
    return LinePlot{.name = stem + "-" + suffix,
                    .title = stem + ": " + title,
                    .x_label = std::move(x_label),
                    .y_label = std::move(y_label),
                    .series = std::move(series)};
  };
  const std::string& out = options.output_unit;
  const std::string& tu = options.time_unit;
  const std::string time = fmt::format("time t [{}]", tu),
                    e1_label = fmt::format("e1 = xd - x1 [{}]", out);
  const bool band = std::isfinite(options.band) && options.band > 0.0;
  const auto band_line = [&](const std::string& title) {
    return fmt::format("{:.17g} with lines lc rgb 'gray40' dt 3 lw 1.5 title {} noenhanced",
                       options.band, quote(title));
  };
  const std::string band_title = fmt::format("band {:.3g} of settling_time", options.band);

  // The reference first and dashed, under the outputs that track it.
  std::vector<Series> outputs{{.label = "reference xd",
                               .csv = traces.front().csv,
                               .x_column = "t",
                               .y_column = "xd",
                               .style = "lines lc rgb 'black' dt 2 lw 2.5"}};
  // What the sensors read, thin and grey behind the truth it measures.
  if (options.measured)
    for (Series& s : each("t", "y_meas", ": measured y")) {
      s.style = "lines lc rgb 'gray70' lw 1";
      outputs.push_back(std::move(s));
    }
  for (Series& s : each("t", "x1", "")) outputs.push_back(std::move(s));
  LinePlot output = figure(
      "output",
      options.measured ? "output x1, measured y and reference xd" : "output x1 and reference xd",
      time, fmt::format("{} [{}]", options.measured ? "x1, y, xd" : "x1, xd", out),
      std::move(outputs));
  if (options.zoom_from < options.zoom_to) {
    output.panels = {
        {.title = "the whole run"},
        {.title = fmt::format("t = {:.4g} to {:.4g} {}{}", options.zoom_from, options.zoom_to, tu,
                              options.zoom_note.empty() ? "" : ", " + options.zoom_note),
         .from = options.zoom_from,
         .to = options.zoom_to,
         .key = false}};
  }

  const LinePlot e1 =
      figure("e1", "tracking error e1 = xd - x1", time, e1_label, each("t", "e1", ""));
  LinePlot e1_log = figure("e1-log", "|e1| on a log scale", time, fmt::format("|e1| [{}]", out),
                           each("t", "e1", ""));
  for (Series& s : e1_log.series) s.absolute = true;
  e1_log.log_y = true;
  // The band on the log scale only: on the linear one it would set the y range.
  if (band) e1_log.extra_gnuplot = {band_line(band_title)};
  // One panel per trace: a chattering command fills a band that would hide the others.
  LinePlot u = figure("u", "control input u (a chattering command is a band)", time,
                      fmt::format("u [{}]", options.input_unit), each("t", "u", ""));
  for (std::size_t i = 0; i < traces.size() && traces.size() > 1; ++i)
    u.panels.push_back({.title = traces[i].label, .series = {i}, .key = false});
  LinePlot phase = figure("phase", "phase plane and sliding line e2 = -c1 e1", e1_label,
                          fmt::format("e2 = xd' - x1' [{} / {}]", out, tu), each("e1", "e2", ""));
  phase.bin_column = "t";
  std::vector<double> slopes;
  for (const TraceSeries& t : traces) {
    if (std::find(slopes.begin(), slopes.end(), t.c1) != slopes.end()) continue;
    slopes.push_back(t.c1);
    phase.extra_gnuplot.push_back(
        fmt::format("-({:.17g})*x with lines dt 2 lw 1.5 title {} noenhanced", t.c1,
                    quote(fmt::format("sliding line c1 = {:g}", t.c1))));
  }

  // What each observer estimates is e3 + (b0 - b) u (docs/maths.md): with b0 != b that
  // differs from the true e3 by the gain mismatch, not by an observer error.
  LinePlot e3 = figure("e3", "e3_hat against what each observer estimates, and the true e3", time,
                       fmt::format("e3 [{} / {}^2]", out, tu), {});
  for (std::size_t i = 0; i < traces.size(); ++i) {
    const TraceSeries& t = traces[i];
    e3.series.push_back({.label = t.label + ": " + t.estimate,
                         .csv = t.csv,
                         .x_column = "t",
                         .y_column = "e3_hat",
                         .style = colour(i)});
    const bool gap = t.estimates_with_gain_gap && t.b0_minus_b != 0.0;
    if (gap && std::isfinite(t.b0_minus_b)) {
      e3.series.push_back(
          {.label = fmt::format("{}: e3 + (b0 - b) u, b0 - b = {:g}: what it estimates", t.label,
                                t.b0_minus_b),
           .csv = t.csv,
           .x_column = "t",
           .y_column = "e3",
           .style = fmt::format("lines lt {} dt 2 lw 1.5", i + 1),
           .plus = {{"u", t.b0_minus_b}}});
    }
    e3.series.push_back({.label = t.label + (t.estimates_with_gain_gap && !gap
                                                 ? ": true e3 (what it estimates: b0 = b)"
                                                 : ": true e3"),
                         .csv = t.csv,
                         .x_column = "t",
                         .y_column = "e3",
                         .style = fmt::format("lines lt {} dt 3 lw 1.5", i + 1)});
  }

  // The key lists every series, one a line below the plot: make room for it.
  if (e3.series.size() > 6) e3.height = 500 + 20 * static_cast<int>(e3.series.size() - 6);

  FigureResult all;
  const LinePlot* plots[] = {&output, &e1, &e1_log, &u, &phase, &e3};
  for (const LinePlot* plot : plots) {
    FigureResult r = draw_cached(out_dir, *plot, cache);
    all.files.insert(all.files.end(), r.files.begin(), r.files.end());
    if (!r.message.empty())
      all.message +=
          fmt::format("{}{}: {}", all.message.empty() ? "" : "\n", plot->name, r.message);
    if (!r.ok) {
      all.ok = false;
      break;
    }
  }
  return all;
}

}  // namespace adrcsm::report
