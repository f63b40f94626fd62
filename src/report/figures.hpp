// adrcsm report: figures drawn by gnuplot.
//
// Each figure is a gnuplot script written next to its outputs (<out_dir>/<name>.gp) and run
// in out_dir by the `gnuplot` executable found on PATH at run time. The script names its
// data and outputs by paths relative to out_dir, so the folder can be moved and re-plotted.
// The four outputs (<name>.svg, <name>.png, <name>.gp and the data it plots,
// <name>.data.csv) are kept only when gnuplot succeeded; on a failure the ones written are
// removed. Failures (no gnuplot, a gnuplot
// error, an unreadable CSV, an unknown column) are reported in FigureResult, never thrown.
#pragma once

#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace adrcsm::report {

/// The number of columns a figure's x range is cut into for drawing (more than the about 700
/// pixel columns of the plot area, so that every pixel column holds at least one). A line
/// series of at most this many rows is written to the figure's data file whole; a longer one
/// column by column: in each column the rows that are its first, its last and its extremes
/// of x and of y, in their order. That envelope keeps each column's extremes, so a signal
/// alternating every sample draws as the band it fills, never as an alias of it. The
/// columns are over the range of `bin_column`.
inline constexpr std::size_t kEnvelopeColumns = 1000;

/// A term c * column added to a series' y.
struct Term {
  std::string column;
  double coefficient;
};

/// One curve: y_column against x_column of a CSV file with a header line. Columns are
/// found by header name. `nan` values are missing points; a series whose x or y column has
/// no value other than nan is left out of the figure (and noted in the message).
struct Series {
  std::string label;
  std::filesystem::path csv;
  std::string x_column;
  std::string y_column;
  /// Non-empty: a heat map, z_column coloured over the (x, y) grid (`with image`); the
  /// rows must form a regular grid. Drawn from the CSV itself.
  std::string z_column{};
  /// Non-empty: a band filled between y_column and y_high_column (`with filledcurves`, the
  /// style's colour at 25 % opacity), drawn from the CSV itself (a sweep's p5-p95 along its
  /// grid: one row per grid point).
  std::string y_high_column{};
  /// The gnuplot style of a curve, e.g. "lines lt 2 dt 2 lw 2" or "points pt 7"; empty:
  /// "lines lw 1.5".
  std::string style{};
  /// y = y_column + the sum of the terms (e3 + (b0 - b) u); a row with a term's value
  /// missing is a missing point.
  std::vector<Term> plus{};
  bool absolute = false;  ///< draw |y|
};

/// One panel of a figure of several: the rows of `series` (indices into LinePlot::series;
/// empty: all) with bin_column in [from, to], cut into columns of their own.
struct PlotPanel {
  std::string title{};
  std::vector<std::size_t> series{};
  double from = -std::numeric_limits<double>::infinity();
  double to = std::numeric_limits<double>::infinity();
  bool key = true;  ///< show the key below this panel
};

struct LinePlot {
  std::string name{};  ///< file stem: writes <out_dir>/<name>.svg, .png, .gp and .data.csv
  std::string title{}, x_label{}, y_label{};
  std::vector<Series> series{};
  /// Extra plot elements appended verbatim to the plot command, e.g.
  /// "-10*x title 'sliding line c1 = 10'".
  std::vector<std::string> extra_gnuplot{};
  bool equal_axes = false;  ///< same scale on both axes (`set size ratio -1`)
  bool log_y = false;       ///< logarithmic y axis; rows with y <= 0 are left out
  /// Height in pixels; 0: 500, or 800 for two panels and 1000 for more. The width is 800.
  int height = 0;
  /// The column whose range is cut into kEnvelopeColumns (the same name in every series'
  /// CSV); empty: x_column. A phase plane (x = e1) is cut along "t".
  std::string bin_column{};
  /// Empty: one panel of every series. Otherwise the panels, stacked top to bottom
  /// (gnuplot's multiplot; the figure grows to 800x800, or 800x1000 from three panels).
  std::vector<PlotPanel> panels{};
  /// gnuplot commands before the plot, e.g. "set logscale xy".
  std::vector<std::string> settings{};
};

struct FigureResult {
  bool ok = true;
  std::string message;                       ///< the error if !ok; notes (skipped series)
  std::vector<std::filesystem::path> files;  ///< the files written
};

/// Draws `plot` as an 800x500 SVG and PNG in out_dir (created if needed), from the data
/// file <name>.data.csv it writes there first: one block per line series (gnuplot's
/// `index`), x,y rows, reduced to kEnvelopeColumns columns as described there.
FigureResult draw(const std::filesystem::path& out_dir, const LinePlot& plot);

/// Whether values in [lo, hi] are drawn on a logarithmic scale: when all are positive and
/// they span more than two decades (hi > 100 lo), or when `log` asks for it and all are
/// positive (a log scale cannot show a value <= 0).
bool use_log_scale(double lo, double hi, bool log);

/// gnuplot commands for a linear `axis` ("x", "y" or "cb") that shows [lo, hi]: tics at a
/// round step (1, 2 or 5 times a power of ten, about four of them) labelled with as many
/// digits as the step needs, so that no two labels read the same (gnuplot's default "% h"
/// writes 0.000055 and 0.00006 both as 6e-05). Fixed-point for magnitudes in [1e-4, 1e6),
/// else d.dde-N. A range of zero width (a constant) is widened by 5 % of |lo| (1 at 0)
/// either side and set explicitly.
std::vector<std::string> linear_axis(const std::string& axis, double lo, double hi);

/// gnuplot commands for a logarithmic `axis`: `set logscale` and labels like 1e-05.
std::vector<std::string> log_axis(const std::string& axis);

/// One simulated run: a CSV with the header t,x1,x2,xd,e1,e2,s,u,e3_hat,e3, the sliding
/// line slope c1 of its controller, what its e3_hat is (sim::estimate_words: the words of
/// the e3 figure's key, and whether it estimates e3 + (b0 - b) u) and b0 - b, the gap
/// between the controller's nominal input gain and the plant's (NaN where the plant's b is
/// not a constant).
struct TraceSeries {
  std::string label;
  std::filesystem::path csv;
  double c1;
  std::string estimate = "e3_hat";
  bool estimates_with_gain_gap = false;
  double b0_minus_b = 0.0;
};

/// What the standard figures need to know beyond the traces.
struct TraceFigureOptions {
  std::string output_unit = "output units";  ///< x1, xd, e1; e2 and e3 per time unit
  std::string input_unit = "plant input units";
  std::string time_unit = "s";
  double band = std::numeric_limits<double>::quiet_NaN();  ///< drawn on the |e1| figure
  /// zoom_from < zoom_to: the output figure's second panel shows t in [zoom_from, zoom_to],
  /// described by zoom_note ("around the last peak of xd").
  double zoom_from = std::numeric_limits<double>::quiet_NaN();
  double zoom_to = std::numeric_limits<double>::quiet_NaN();
  std::string zoom_note{};
  /// The sensors change y (noise, quantisation, bias, delay): the output figure draws each
  /// trace's measured y_meas lightly, in grey, behind its true output.
  bool measured = false;
};

/// The standard figures of one scenario, one colour per trace in all of them:
/// <stem>-output (the reference xd first, dashed, then x1 of each trace vs t, behind them
/// the measured y_meas when options.measured; a second panel of the zoom window), <stem>-e1,
/// <stem>-e1-log (|e1| on a log scale, with the band), <stem>-u (one panel per trace: a chattering
/// command is a band that would hide the others), <stem>-phase (e2 vs e1 with the sliding line e2 =
/// -c1 e1 for each distinct c1) and <stem>-e3 (e3_hat of each trace beside what its observer
/// estimates, e3 + (b0 - b) u, and the true e3 where known). Stops at the first figure that
/// fails; `files` then lists the figures already written.
FigureResult draw_trace_figures(const std::filesystem::path& out_dir, const std::string& stem,
                                const std::vector<TraceSeries>& traces,
                                const TraceFigureOptions& options = {});

}  // namespace adrcsm::report
