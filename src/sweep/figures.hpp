// adrcsm sweep: the figures of a sweep (docs/sweeps.md), drawn from the files SweepReport
// wrote: a CDF per metric without a grid, the metric along one grid axis, a heat map per
// group over two.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "sweep/report.hpp"
#include "sweep/stats.hpp"

namespace adrcsm::sweep {

/// The range of the finite values added; empty() until one is.
struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void add(const Range& r) {
    add(r.lo);
    add(r.hi);
  }
  bool empty() const { return lo > hi; }
};

/// One group's metric over the grid points so far: the ranges of the points' min and max,
/// of their p5 and p95, and of their p50; the completed runs with a null value, and all.
struct MetricRanges {
  Range min_max, band, p50;
  long undefined = 0, completed = 0;
};

/// What the figures are drawn from; the vectors are indexed [group * metrics + metric].
struct SweepFigureData {
  const std::filesystem::path& dir;  ///< the sweep's folder, with stats-*.csv and cdf-*.csv
  const SweepDesign& design;
  const std::vector<MetricRanges>& ranges;
  const std::vector<GroupCounts>& totals;       ///< per group, over the whole sweep
  const std::vector<MetricStats>& first_point;  ///< the statistics of the first grid point
};

/// "7 draws", "1 draw": the draws per grid point, as titles and summary.md say it.
std::string draws_note(const SweepDesign& design);

/// Draws the figures into data.dir; returns the PNG names, and the problems in `message`
/// (one a line, appended). ok is set false when a figure failed.
std::vector<std::string> draw_sweep_figures(const SweepFigureData& data, std::string& message,
                                            bool& ok);

}  // namespace adrcsm::sweep
