// adrcsm report: the envelope of a series, internal to src/report: the rows of a CSV that a
// figure draws, at most six per column of its panel, so that a chattering trace of a million
// samples is drawn as the band it fills, never thinned into a line.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "figures.hpp"

namespace adrcsm::report::detail {

struct Point {
  std::size_t row;
  double x, y;
};

// The rows of one column that are drawn: its first and last, and its extremes of x and y.
struct Bin {
  bool any = false;
  Point first{}, last{}, min_x{}, max_x{}, min_y{}, max_y{};
  void add(const Point& p) {
    if (!any) {
      first = last = min_x = max_x = min_y = max_y = p;
      any = true;
      return;
    }
    last = p;
    if (p.x < min_x.x) min_x = p;
    if (p.x > max_x.x) max_x = p;
    if (p.y < min_y.y) min_y = p;
    if (p.y > max_y.y) max_y = p;
  }
  // The distinct rows kept, in row order (at most 6).
  void write(std::string& out) const {
    if (!any) return;
    Point kept[] = {first, min_x, max_x, min_y, max_y, last};
    std::sort(std::begin(kept), std::end(kept),
              [](const Point& a, const Point& b) { return a.row < b.row; });
    for (std::size_t i = 0; i < std::size(kept); ++i) {
      if (i > 0 && kept[i].row == kept[i - 1].row) continue;
      fmt::format_to(std::back_inserter(out), "{},{}\n", kept[i].x, kept[i].y);
    }
  }
};

// The rows of a series in [lo, hi] of the bin column: all of them when the series has at
// most kEnvelopeColumns rows (whatever their spacing: a log-spaced sweep bunches rows into
// a linear column), else kEnvelopeColumns columns over [lo, hi].
struct Panel {
  double lo, hi;
  bool whole;
  std::vector<Bin> bins = std::vector<Bin>(whole ? 0 : kEnvelopeColumns);
  std::vector<Point> rows{};  // whole: every row, at most kEnvelopeColumns
  std::size_t points = 0;
  double y_min = std::numeric_limits<double>::infinity(), y_max = -y_min;
  void add(double b, const Point& p) {
    if (!(b >= lo && b <= hi)) return;
    y_min = std::min(y_min, p.y);
    y_max = std::max(y_max, p.y);
    ++points;
    if (whole) {
      rows.push_back(p);
      return;
    }
    const double f = hi > lo ? (b - lo) / (hi - lo) : 0.0;
    const auto j = std::min(kEnvelopeColumns - 1,
                            static_cast<std::size_t>(f * static_cast<double>(kEnvelopeColumns)));
    bins[j].add(p);
  }
  void write(std::string& out) const {
    for (const Point& p : rows) fmt::format_to(std::back_inserter(out), "{},{}\n", p.x, p.y);
    for (const Bin& bin : bins) bin.write(out);
  }
};

struct Columns {
  std::size_t bin, x, y;
  std::vector<std::pair<std::size_t, double>> plus;  // column index, coefficient
};

/// Streams the series' CSV once into every panel (O(kEnvelopeColumns) memory per panel); an
/// error message, or empty.
std::string envelope(const std::filesystem::path& csv, const Columns& c, const Series& s,
                     bool log_y, std::vector<Panel>& panels);

}  // namespace adrcsm::report::detail
