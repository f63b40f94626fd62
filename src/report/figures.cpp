#include "figures.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string_view>
#include <variant>

#include "envelope.hpp"
#include "figure_support.hpp"
#include "process.hpp"

namespace adrcsm::report {
namespace {

namespace fs = std::filesystem;
using namespace detail;

constexpr const char* kSize = "size 800,500";
constexpr const char* kTallSize = "size 800,800";     // two panels
constexpr const char* kTallerSize = "size 800,1000";  // three or more

// A round tic step (1, 2 or 5 times a power of ten) that cuts `range` into about four.
double tic_step(double range) {
  if (!(range > 0.0) || !std::isfinite(range)) return 0.0;
  const double raw = range / 4.0, decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0})
    if (m * decade >= raw) return m * decade;
  return 10.0 * decade;
}

// The y axis of a panel whose values differ only past the sixth significant digit (the
// zoom on a settled output, 1 +- 1e-11): gnuplot's "% h" labels every tic alike ("1"), so
// such a panel gets linear_axis's tics and labels. Empty for other panels and log scales.
std::vector<std::string> fine_axis(const LinePlot& plot, const std::pair<double, double>& range) {
  const auto [lo, hi] = range;
  if (plot.log_y || !std::isfinite(lo) || !std::isfinite(hi) || lo > hi) return {};
  const double biggest = std::max(std::abs(lo), std::abs(hi)), step = tic_step(hi - lo);
  if (!(biggest > 0.0) || (step > 0.0 && step >= 1e-5 * biggest)) return {};
  return linear_axis("y", lo, hi);
}

// What a figure's series become: the plot elements per panel, each panel's y range, the
// data blocks of the .data.csv file, and notes on series skipped.
struct SeriesOut {
  std::vector<std::vector<std::string>> elements;  // per panel
  std::vector<std::pair<double, double>> y_range;
  std::vector<std::string> notes;
  std::string blocks;
  std::size_t block = 0;
};

// The range the columns cut: the bin column's over every line series of the figure; or the
// error.
std::variant<std::pair<double, double>, std::string> bin_range(const LinePlot& plot,
                                                               CsvCache& cache) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Series& s : plot.series) {
    if (!s.z_column.empty()) continue;
    const CsvInfo& info = csv_info(cache, s.csv);
    if (!info.error.empty()) return info.error;
    const std::string& name = plot.bin_column.empty() ? s.x_column : plot.bin_column;
    const auto b = info.find(name);
    if (!b) return missing_column(info, s.csv, name);
    lo = std::min(lo, info.min[*b]);
    hi = std::max(hi, info.max[*b]);
  }
  return std::pair{lo, hi};
}

// Series `index` of the plot into out (a heat map, a band, or a line cut into the columns
// of each panel it is drawn in); "" or the error.
std::string add_series(const LinePlot& plot, std::size_t index, CsvCache& cache,
                       const fs::path& dir, const fs::path& data, double lo, double hi,
                       const std::vector<PlotPanel>& specs, SeriesOut& out) {
  std::error_code ec;
  auto& elements = out.elements;
  auto& y_range = out.y_range;
  auto& notes = out.notes;
  auto& blocks = out.blocks;
  auto& block = out.block;
  const Series& s = plot.series[index];
  const CsvInfo& info = csv_info(cache, s.csv);
  if (!info.error.empty()) return info.error;
  const auto x = info.find(s.x_column), y = info.find(s.y_column);
  if (!x) return missing_column(info, s.csv, s.x_column);
  if (!y) return missing_column(info, s.csv, s.y_column);
  if (!info.has_value[*x] || !info.has_value[*y]) {
    const auto& empty_column = info.has_value[*x] ? s.y_column : s.x_column;
    notes.push_back(fmt::format("skipped series '{}': column '{}' of '{}' has no values", s.label,
                                empty_column, s.csv.string()));
    return "";
  }
  if (!s.z_column.empty()) {
    const auto z = info.find(s.z_column);
    if (!z) return missing_column(info, s.csv, s.z_column);
    // Relative to the figure's folder, where gnuplot runs: the folder can move.
    const fs::path csv = fs::absolute(s.csv, ec).lexically_relative(dir);
    // The plot's title names what is coloured: no key entry.
    elements[0].push_back(fmt::format("{} skip 1 using {}:{}:{} with image notitle",
                                      quote(csv.string()), *x + 1, *y + 1, *z + 1));
    return "";
  }
  if (!s.y_high_column.empty()) {
    const auto high = info.find(s.y_high_column);
    if (!high) return missing_column(info, s.csv, s.y_high_column);
    const fs::path csv = fs::absolute(s.csv, ec).lexically_relative(dir);
    const std::string style = s.style.empty() ? "lc 1" : s.style;
    elements[0].push_back(fmt::format(
        "{} skip 1 using {}:{}:{} with filledcurves {} fs transparent solid 0.25 noborder "
        "title {} noenhanced",
        quote(csv.string()), *x + 1, *y + 1, *high + 1, style, quote(s.label)));
    return "";
  }
  Columns c{*info.find(plot.bin_column.empty() ? s.x_column : plot.bin_column), *x, *y, {}};
  for (const Term& t : s.plus) {
    const auto k = info.find(t.column);
    if (!k) return missing_column(info, s.csv, t.column);
    c.plus.emplace_back(*k, t.coefficient);
  }
  // The panels this series is drawn in, each cut into columns of its own range.
  std::vector<std::size_t> in;
  std::vector<Panel> cut;
  for (std::size_t p = 0; p < specs.size(); ++p) {
    const auto& only = specs[p].series;
    if (!only.empty() && std::find(only.begin(), only.end(), index) == only.end()) continue;
    in.push_back(p);
    cut.push_back(
        {std::max(lo, specs[p].from), std::min(hi, specs[p].to), info.rows <= kEnvelopeColumns});
  }
  if (const std::string e = envelope(s.csv, c, s, plot.log_y, cut); !e.empty()) return e;
  const std::string style = s.style.empty() ? "lines lw 1.5" : s.style;
  bool drawn = false;
  for (std::size_t i = 0; i < cut.size(); ++i) {
    if (cut[i].points == 0) continue;
    drawn = true;
    y_range[in[i]].first = std::min(y_range[in[i]].first, cut[i].y_min);
    y_range[in[i]].second = std::max(y_range[in[i]].second, cut[i].y_max);
    blocks += fmt::format("# {}, panel {}\n", s.label, in[i] + 1);
    cut[i].write(blocks);
    blocks += "\n\n";
    elements[in[i]].push_back(fmt::format("{} index {} using 1:2 with {} title {} noenhanced",
                                          quote(data.string()), block++, style, quote(s.label)));
  }
  if (!drawn)
    notes.push_back(fmt::format("skipped series '{}': no point of '{}' to draw{}", s.label,
                                s.csv.string(), plot.log_y ? " on a log scale" : ""));
  return "";
}

// The plot commands: one panel, or stacked panels (the figure's title over all, each
// panel's own above it, the x label under the last only).
std::string panels_body(const LinePlot& plot, const std::vector<PlotPanel>& specs,
                        const SeriesOut& out, double lo, double hi) {
  const auto& elements = out.elements;
  const auto& y_range = out.y_range;
  const auto plot_command = [](const std::vector<std::string>& e) {
    return fmt::format("plot {}\n", fmt::join(e, ", \\\n     "));
  };
  // More than four panels go in two columns, each at least ~190 pixels high.
  const std::size_t columns = specs.size() > 4 ? 2 : 1;
  const std::size_t rows = (specs.size() + columns - 1) / columns;
  std::string body;
  if (specs.size() == 1) {
    const std::vector<std::string> fine = fine_axis(plot, y_range[0]);
    body = fmt::format("{}", fmt::join(fine, "\n")) + (fine.empty() ? "" : "\n") +
           "set key below\n" + plot_command(elements[0]);
  } else {
    // Stacked panels: the figure's title over all, each panel's own above it, the x label
    // under the last only.
    body = fmt::format("set multiplot layout {},{} title {} noenhanced\n", rows, columns,
                       quote(plot.title));
    for (std::size_t p = 0; p < specs.size(); ++p) {
      const double from = std::max(lo, specs[p].from), to = std::min(hi, specs[p].to);
      body += fmt::format("set title {} noenhanced\n", quote(specs[p].title));
      body += specs[p].key ? "set key below\n" : "unset key\n";
      body += p + columns >= specs.size()  // the bottom row
                  ? fmt::format("set xlabel {} noenhanced\n", quote(plot.x_label))
                  : "unset xlabel\n";
      if (from < to) body += fmt::format("set xrange [{:.17g}:{:.17g}]\n", from, to);
      // gnuplot picks y tics for the range, not the panel's height: in a short panel they
      // crowd. About four a panel.
      const double step = tic_step(y_range[p].second - y_range[p].first);
      const std::vector<std::string> fine = fine_axis(plot, y_range[p]);
      body += !fine.empty() ? fmt::format("{}\n", fmt::join(fine, "\n"))
              : specs.size() > 2 && !plot.log_y && step > 0.0
                  ? fmt::format("set ytics {:.17g}\n", step)
                  : "set ytics autofreq\n";
      body += elements[p].empty() ? "plot NaN notitle\n" : plot_command(elements[p]);
      if (!fine.empty()) body += "set format y '% h'\nset yrange [*:*]\n";
    }
    body += fmt::format(
        "unset multiplot\nset xrange [*:*]\nset title {} noenhanced\nset xlabel {} noenhanced\n",
        quote(plot.title), quote(plot.x_label));
  }
  return body;
}

// The .gp script that writes the figure's .svg and .png from its .data.csv.
std::string gnuplot_script(const LinePlot& plot, const std::vector<PlotPanel>& specs,
                           const std::string& body, const fs::path& svg, const fs::path& png,
                           const fs::path& data) {
  const std::size_t columns = specs.size() > 4 ? 2 : 1;
  const std::size_t rows = (specs.size() + columns - 1) / columns;
  const std::string size = plot.height > 0     ? fmt::format("size 800,{}", plot.height)
                           : columns > 1       ? fmt::format("size 1000,{}", 150 + 190 * rows)
                           : specs.size() == 1 ? kSize
                           : specs.size() == 2 ? kTallSize
                                               : kTallerSize;
  return fmt::format(
      "# Generated by adrcsm::report. In this folder, `gnuplot {0}.gp` writes {0}.svg and\n"
      "# {0}.png from {9} (paths are relative to it); gnuplot -e \"svg_out='a.svg';\n"
      "# png_out='a.png'\" {0}.gp writes elsewhere. {9} holds every sample of a series, or\n"
      "# where it has more than {10} columns can show, each column's first, last and extreme\n"
      "# rows: a signal that alternates every sample draws as the band it fills.\n"
      "if (!exists(\"svg_out\")) svg_out = {1}\n"
      "if (!exists(\"png_out\")) png_out = {2}\n"
      "set datafile separator comma\n"
      "set datafile missing NaN\n"
      "set title {3} noenhanced\n"
      "set xlabel {4} noenhanced\n"
      "set ylabel {5} noenhanced\n"
      "set grid\n{6}"
      "set terminal svg {7} noenhanced background rgb 'white'\n"
      "set output svg_out\n"
      "{8}"
      "set output\n"
      "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {{\n"
      "  set terminal pngcairo {7} noenhanced\n"
      "}} else {{\n"
      "  set terminal png {7} noenhanced\n"
      "}}\n"
      "set output png_out\n"
      "{8}"
      "set output\n",
      plot.name, quote(svg.string()), quote(png.string()), quote(plot.title), quote(plot.x_label),
      quote(plot.y_label),
      std::string(plot.equal_axes ? "set size ratio -1\n" : "") +
          (plot.log_y ? "set logscale y\nset format y '%.0e'\n" : "") +
          fmt::format("{}", fmt::join(plot.settings, "\n")) + (plot.settings.empty() ? "" : "\n"),
      size, body, data.string(), kEnvelopeColumns);
}

}  // namespace

// The figure of `plot`, its CSV files scanned once into `cache` (several figures share them).
FigureResult detail::draw_cached(const fs::path& out_dir, const LinePlot& plot, CsvCache& cache) {
  if (plot.name.empty() || plot.name.find('/') != std::string::npos)
    return failure(fmt::format("invalid figure name '{}'", plot.name));
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  const fs::path dir = fs::absolute(out_dir, ec);
  if (ec || !fs::is_directory(dir, ec))
    return failure(fmt::format("cannot create output directory '{}'", out_dir.string()));

  const fs::path svg = plot.name + ".svg", png = plot.name + ".png", gp = plot.name + ".gp",
                 data = plot.name + ".data.csv";
  const auto range = bin_range(plot, cache);
  if (const auto* e = std::get_if<std::string>(&range)) return failure(*e);
  const auto [lo, hi] = std::get<std::pair<double, double>>(range);

  FigureResult result;
  const std::vector<PlotPanel> specs =
      plot.panels.empty() ? std::vector<PlotPanel>{PlotPanel{}} : plot.panels;
  SeriesOut out;
  out.elements.resize(specs.size());
  out.y_range.assign(specs.size(), {std::numeric_limits<double>::infinity(),
                                    -std::numeric_limits<double>::infinity()});
  for (std::size_t index = 0; index < plot.series.size(); ++index)
    if (std::string e = add_series(plot, index, cache, dir, data, lo, hi, specs, out); !e.empty())
      return failure(std::move(e));
  auto& notes = out.notes;
  for (auto& e : out.elements)
    if (!e.empty()) e.insert(e.end(), plot.extra_gnuplot.begin(), plot.extra_gnuplot.end());
  if (std::all_of(out.elements.begin(), out.elements.end(),
                  [](const auto& e) { return e.empty(); })) {
    return failure(
        fmt::format("figure '{}' has nothing to plot ({})", plot.name,
                    notes.empty() ? "no series" : fmt::format("{}", fmt::join(notes, "; "))));
  }
  const std::string script =
      gnuplot_script(plot, specs, panels_body(plot, specs, out, lo, hi), svg, png, data);
  const std::string& blocks = out.blocks;

  const std::optional<fs::path> gnuplot = find_on_path("gnuplot");
  if (!gnuplot) {
    const char* path = std::getenv("PATH");
    return failure(
        fmt::format("cannot run command 'gnuplot': not found on PATH ({})", path ? path : "unset"));
  }
  // The four files appear together or not at all: on any failure the ones written go.
  const std::vector<fs::path> files = {dir / svg, dir / png, dir / gp, dir / data};
  auto fail = [&](std::string message) {
    for (const auto& f : files) fs::remove(f, ec);
    return failure(std::move(message));
  };
  if (!write_file(dir / data, blocks))
    return fail(fmt::format("cannot write '{}': {}", (dir / data).string(), std::strerror(errno)));
  if (!write_file(dir / gp, script))
    return fail(fmt::format("cannot write '{}': {}", (dir / gp).string(), std::strerror(errno)));
  const std::vector<std::string> argv = {gnuplot->string(), gp.string()};
  const RunResult run_result = run(argv, dir);
  if (!run_result.failure.empty()) {
    return fail(fmt::format("command `{}` in '{}' {}: {}", shell_words(argv), dir.string(),
                            run_result.failure, strip_space(run_result.errors)));
  }
  for (const auto& f : files) {
    if (f == dir / data) continue;  // empty when every series is a heat map
    if (fs::file_size(f, ec) == 0 || ec)
      return fail(fmt::format("gnuplot did not write '{}'", f.string()));
  }
  result.files = files;
  if (!strip_space(run_result.errors).empty())
    notes.push_back(fmt::format("gnuplot: {}", strip_space(run_result.errors)));
  result.message = fmt::format("{}", fmt::join(notes, "; "));
  return result;
}

bool use_log_scale(double lo, double hi, bool log) {
  if (!(lo > 0.0) || !std::isfinite(lo) || !std::isfinite(hi)) return false;
  return log || hi > 100.0 * lo;
}

std::vector<std::string> linear_axis(const std::string& axis, double lo, double hi) {
  std::vector<std::string> out;
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) return out;
  if (!(hi - lo > 1e-12 * std::max(std::abs(lo), std::abs(hi)))) {
    const double pad = lo != 0.0 ? 0.05 * std::abs(lo) : 1.0;
    lo -= pad;
    hi += pad;
    out.push_back(fmt::format("set {}range [{:.17g}:{:.17g}]", axis, lo, hi));
  }
  const double step = tic_step(hi - lo);
  if (!(step > 0.0)) return out;  // a range past the largest double: gnuplot's own tics
  const int k = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  const double biggest = std::max(std::abs(lo), std::abs(hi));
  std::string format;
  if (biggest >= 1e-4 && biggest < 1e6) {
    format = fmt::format("%.{}f", std::max(0, -k));
  } else {
    const int e = static_cast<int>(std::floor(std::log10(biggest)));
    format = fmt::format("%.{}e", std::clamp(e - k, 0, 10));
  }
  out.push_back(fmt::format("set {}tics {:.15g}", axis, step));
  out.push_back(fmt::format("set format {} '{}'", axis, format));
  return out;
}

std::vector<std::string> log_axis(const std::string& axis) {
  return {fmt::format("set logscale {}", axis), fmt::format("set format {} '%.0e'", axis)};
}

FigureResult draw(const fs::path& out_dir, const LinePlot& plot) {
  CsvCache cache;
  return draw_cached(out_dir, plot, cache);
}

}  // namespace adrcsm::report
