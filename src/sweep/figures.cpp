#include "sweep/figures.hpp"

#include <fmt/format.h>

#include "report/figures.hpp"

namespace adrcsm::sweep {
namespace {

namespace fs = std::filesystem;

std::string metric_label(const SweepDesign& d, const std::string& m) {
  return fmt::format("{} [{}]", m, metric_unit(m, d.plot));
}

void draw(const std::filesystem::path& dir, const report::LinePlot& plot,
          std::vector<std::string>& files, std::string& message, bool& ok) {
  const report::FigureResult r = report::draw(dir, plot);
  if (!r.ok) ok = false;
  if (r.ok) files.push_back(plot.name + ".png");
  if (!r.message.empty())
    message += fmt::format("{}figure {}: {}", message.empty() ? "" : "\n", plot.name, r.message);
}

std::size_t colour(std::size_t g) { return g + 1; }

// Earlier groups drawn wider, so that a curve on top of another leaves it visible.
double width(const SweepDesign& d, std::size_t g) {
  return 1.5 + static_cast<double>(std::min<std::size_t>(d.groups.size() - 1 - g, 3));
}

// Draws without a grid: the empirical CDF of every group on one axis.
report::LinePlot cdf_plot(const SweepFigureData& data, std::size_t m, const Range& all) {
  const SweepDesign& d = data.design;
  const std::size_t nm = d.metrics.size();
  const std::string& metric = d.metrics[m];
  const bool log = report::use_log_scale(all.lo, all.hi, d.log);
  report::LinePlot plot{
      .name = "cdf-" + metric,
      .title = fmt::format("{}: empirical CDF of {} over {}", d.scenario, metric, draws_note(d)),
      .x_label = metric_label(d, metric) + (log ? ", log scale" : ""),
      .y_label = "fraction of completed runs with a value <= x"};
  plot.bin_column = log ? metric + ".log10" : metric;
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    const GroupCounts& c = data.totals[g];
    const MetricStats& s = data.first_point[g * nm + m];
    std::string label = fmt::format("{} (n = {}", d.groups[g], s.stats.n);
    if (c.not_completed() > 0) label += fmt::format(", {} did not complete", c.not_completed());
    if (s.undefined > 0) label += fmt::format(", {} undefined", s.undefined);
    plot.series.push_back({.label = label + ")",
                           .csv = data.dir / ("cdf-" + d.group_stems[g] + ".csv"),
                           .x_column = metric,
                           .y_column = metric + ".F",
                           .style = fmt::format("steps lt {} lw {}", colour(g), width(d, g))});
  }
  plot.settings = log ? report::log_axis("x") : report::linear_axis("x", all.lo, all.hi);
  plot.settings.push_back("set yrange [0:1.02]");
  plot.settings.push_back(
      "set ytics ('0' 0, '0.05' 0.05, '0.25' 0.25, '0.5' 0.5, "
      "'0.75' 0.75, '0.95' 0.95, '1' 1)");
  plot.settings.push_back("set key below maxrows 4");
  return plot;
}

// One axis: the metric along the grid, p50 with its p5-p95 band under draws, else the value.
report::LinePlot line_plot(const SweepFigureData& data, std::size_t m, const Range& all,
                           const Range& band) {
  const SweepDesign& d = data.design;
  const std::size_t nm = d.metrics.size();
  const std::string& metric = d.metrics[m];
  const Range shown = d.samples > 0 ? band : all;
  const bool log = report::use_log_scale(shown.lo, shown.hi, d.log);
  const std::string& key = d.axis_keys[0];
  report::LinePlot plot{.name = "sweep-" + metric,
                        .title = d.samples > 0
                                     ? fmt::format("{}: {}, median and 5-95 % band of {} per point",
                                                   d.scenario, metric, draws_note(d))
                                     : fmt::format("{}: {} along {}", d.scenario, metric, key),
                        .x_label = key,
                        .y_label = metric_label(d, metric) + (log ? ", log scale" : "")};
  plot.log_y = log;
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    const fs::path csv = data.dir / ("stats-" + d.group_stems[g] + ".csv");
    if (d.samples > 0)
      plot.series.push_back({.label = d.groups[g] + " p5-p95",
                             .csv = csv,
                             .x_column = key,
                             .y_column = metric + ".p5",
                             .y_high_column = metric + ".p95",
                             .style = fmt::format("lc {}", colour(g))});
    // The statistics are of the defined values: say how many runs had none.
    const MetricRanges& r = data.ranges[g * nm + m];
    const std::string undefined =
        r.undefined > 0
            ? fmt::format(" ({} of {} completed runs undefined)", r.undefined, r.completed)
            : "";
    plot.series.push_back(
        {.label = (d.samples > 0 ? d.groups[g] + " p50" : d.groups[g]) + undefined,
         .csv = csv,
         .x_column = key,
         .y_column = metric + ".p50",
         .style = fmt::format("linespoints lt {} pt 7 ps {} lw {}", colour(g),
                              0.5 + 0.5 * width(d, g), width(d, g))});
  }
  if (!log) plot.settings = report::linear_axis("y", shown.lo, shown.hi);
  plot.settings.push_back("set key below maxrows 4");
  return plot;
}

// The edge of a heat map's axis: half a step beyond its first or last value.
double edge(const std::vector<double>& v, bool high) {
  const double half =
      v.size() > 1 ? 0.5 * std::abs(v[1] - v[0]) : (v[0] != 0 ? 0.05 * std::abs(v[0]) : 0.5);
  return high ? std::max(v.front(), v.back()) + half : std::min(v.front(), v.back()) - half;
}

// Two axes: a heat map per group, of the value or the p50 of the point's draws.
std::vector<report::LinePlot> heat_maps(const SweepFigureData& data, std::size_t m) {
  const SweepDesign& d = data.design;
  const std::size_t nm = d.metrics.size();
  const std::string& metric = d.metrics[m];
  const auto& xs = d.axis_values[0];
  const auto& ys = d.axis_values[1];
  std::vector<report::LinePlot> plots;
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    const Range p50 = data.ranges[g * nm + m].p50;
    if (p50.empty()) continue;
    const bool log = report::use_log_scale(p50.lo, p50.hi, d.log);
    report::LinePlot plot{
        .name = "sweep-" + d.group_stems[g] + "-" + metric,
        .title = d.samples > 0 ? fmt::format("{}: {} of {}, median of {} per point", d.scenario,
                                             metric, d.groups[g], draws_note(d))
                               : fmt::format("{}: {} of {}", d.scenario, metric, d.groups[g]),
        .x_label = d.axis_keys[0],
        .y_label = d.axis_keys[1]};
    plot.series.push_back({.label = d.groups[g],
                           .csv = data.dir / ("stats-" + d.group_stems[g] + ".csv"),
                           .x_column = d.axis_keys[0],
                           .y_column = d.axis_keys[1],
                           .z_column = metric + ".p50"});
    plot.settings = {fmt::format("set xrange [{:.17g}:{:.17g}]", edge(xs, false), edge(xs, true)),
                     fmt::format("set yrange [{:.17g}:{:.17g}]", edge(ys, false), edge(ys, true)),
                     fmt::format("set cblabel '{}{}' offset 1,0 noenhanced",
                                 metric_label(d, metric), log ? ", log scale" : ""),
                     "set rmargin 14", "unset grid"};
    for (const std::string& s :
         log ? report::log_axis("cb") : report::linear_axis("cb", p50.lo, p50.hi))
      plot.settings.push_back(s);
    plots.push_back(std::move(plot));
  }
  return plots;
}

}  // namespace

std::string draws_note(const SweepDesign& d) {
  return fmt::format("{} draw{}", d.samples, d.samples == 1 ? "" : "s");
}

std::vector<std::string> draw_sweep_figures(const SweepFigureData& data, std::string& message,
                                            bool& ok) {
  const SweepDesign& d = data.design;
  std::vector<std::string> files;
  const std::size_t nm = d.metrics.size();
  const std::size_t axes = d.axis_keys.size();
  for (std::size_t m = 0; m < nm; ++m) {
    Range all, band;
    for (std::size_t g = 0; g < d.groups.size(); ++g) {
      all.add(data.ranges[g * nm + m].min_max);
      band.add(data.ranges[g * nm + m].band);
    }
    if (all.empty()) {
      message += fmt::format("{}no figure of {}: no run that completed has a value of it",
                             message.empty() ? "" : "\n", d.metrics[m]);
      continue;
    }
    if (axes == 0) draw(data.dir, cdf_plot(data, m, all), files, message, ok);
    if (axes == 1) draw(data.dir, line_plot(data, m, all, band), files, message, ok);
    if (axes == 2)
      for (const report::LinePlot& plot : heat_maps(data, m))
        draw(data.dir, plot, files, message, ok);
  }
  if (axes > 2)
    message += fmt::format("{}no figures: a grid of {} axes (figures show 1 or 2)",
                           message.empty() ? "" : "\n", axes);
  return files;
}

}  // namespace adrcsm::sweep
