#include "sweep/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "report/figures.hpp"
#include "report/writers.hpp"
#include "sweep/figures.hpp"

namespace adrcsm::sweep {
namespace {

namespace fs = std::filesystem;

constexpr int kReasons = 5;
static_assert(static_cast<int>(sim::StopReason::kInvalidDraw) + 1 == kReasons,
              "every reason is counted (GroupCounts::reasons)");
// summary.md lists the statistics of at most this many grid points (stats.json has all).
constexpr std::size_t kSummaryPoints = 20;

std::string json_string(const std::string& s) {
  return nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// A JSON number, or null when it is not finite.
std::string json_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

std::string csv_number(double v) {
  std::string out;
  report::append_number(out, v);
  return out;
}

std::string cell(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : "-"; }

// The statistic columns of stats-<group>.csv and the summary, in order.
constexpr const char* kStatNames[] = {"n",  "undefined", "mean", "sd", "min",
                                      "p5", "p50",       "p95",  "max"};
std::vector<double> stat_values(const MetricStats& m) {
  const SampleStats& s = m.stats;
  return {static_cast<double>(s.n),
          static_cast<double>(m.undefined),
          s.mean,
          s.sd,
          s.min,
          s.p5,
          s.p50,
          s.p95,
          s.max};
}

std::string reasons_text(const GroupCounts& c) {
  std::string out;
  for (int r = 1; r < kReasons; ++r)
    if (c.reasons[r] > 0)
      out += fmt::format("{}{} {}", out.empty() ? "" : ", ",
                         sim::reason_key(static_cast<sim::StopReason>(r)), c.reasons[r]);
  return out.empty() ? "-" : out;
}

std::string rate_text(const GroupCounts& c) {
  return c.runs > 0 ? fmt::format("{:.3g} %", 100.0 * static_cast<double>(c.not_completed()) /
                                                  static_cast<double>(c.runs))
                    : "-";
}

}  // namespace

struct SweepReport::Impl {
  fs::path dir;
  SweepDesign d;
  long draws, points = 0;
  PointStats point;
  report::OutputFile json;
  std::vector<std::unique_ptr<report::OutputFile>> stats_csv;
  std::vector<GroupCounts> totals;
  std::vector<MetricRanges> ranges;  // [group * metrics + metric]
  struct Kept {
    std::vector<double> grid;
    std::vector<GroupCounts> counts;
    std::vector<MetricStats> stats;  // [group * metrics + metric]
  };
  std::vector<Kept> kept;  // the first kSummaryPoints points, for summary.md

  Impl(fs::path dir_in, SweepDesign design)
      : dir(std::move(dir_in)),
        d(std::move(design)),
        draws(std::max(1L, d.samples)),
        point(d.groups.size(), d.metrics, draws),
        json(dir / "stats.json"),
        totals(d.groups.size()),
        ranges(d.groups.size() * d.metrics.size()) {
    auto& o = json.stream();
    o << "{\n  \"scenario\": " << json_string(d.scenario) << ",\n  \"runs\": " << d.runs
      << ",\n  \"samples\": " << d.samples << ",\n  \"seed\": " << d.seed << ",\n  \"grid\": [";
    for (std::size_t a = 0; a < d.axis_keys.size(); ++a) {
      o << (a ? ", " : "") << "{\"key\": " << json_string(d.axis_keys[a]) << ", \"values\": [";
      for (std::size_t k = 0; k < d.axis_values[a].size(); ++k)
        o << (k ? ", " : "") << json_number(d.axis_values[a][k]);
      o << "]}";
    }
    o << "],\n  \"vary\": [";
    for (std::size_t v = 0; v < d.varies.size(); ++v)
      o << (v ? ", " : "") << json_string(d.varies[v]);
    o << "],\n  \"units\": {";
    for (std::size_t m = 0; m < d.metrics.size(); ++m)
      o << (m ? ", " : "") << json_string(d.metrics[m]) << ": "
        << json_string(metric_unit(d.metrics[m], d.plot));
    o << "},\n  \"points\": [";
    for (std::size_t g = 0; g < d.groups.size(); ++g) {
      stats_csv.push_back(
          std::make_unique<report::OutputFile>(dir / ("stats-" + d.group_stems[g] + ".csv")));
      auto& s = stats_csv.back()->stream();
      s << "point";
      for (const auto& k : d.axis_keys) s << ',' << k;
      s << ",runs,not_completed";
      for (const auto& m : d.metrics)
        for (const char* stat : kStatNames) s << ',' << m << '.' << stat;
      s << '\n';
    }
  }

  std::string group_json(std::size_t g, const GroupCounts& c) const {
    const std::string &name = d.group_names[g], &channel = d.group_channels[g];
    std::string out = fmt::format(
        "{{\"name\": {}, \"channel\": {}, \"runs\": {}, \"not_completed\": {}, "
        "\"not_completed_rate\": {}, \"reasons\": {{",
        json_string(name), json_string(channel), c.runs, c.not_completed(),
        c.runs > 0
            ? json_number(static_cast<double>(c.not_completed()) / static_cast<double>(c.runs))
            : "null");
    for (int r = 0; r < kReasons; ++r)
      out +=
          fmt::format("{}{}: {}", r ? ", " : "",
                      json_string(sim::reason_key(static_cast<sim::StopReason>(r))), c.reasons[r]);
    out += "}";
    return out;
  }

  void end_point(const std::vector<double>& grid) {
    point.finish();
    auto& o = json.stream();
    o << (points ? "," : "") << "\n    {\"point\": " << points << ", \"grid\": {";
    for (std::size_t a = 0; a < d.axis_keys.size(); ++a)
      o << (a ? ", " : "") << json_string(d.axis_keys[a]) << ": " << json_number(grid[a]);
    o << "}, \"controllers\": [";
    const std::size_t nm = d.metrics.size();
    for (std::size_t g = 0; g < d.groups.size(); ++g) {
      const GroupCounts& c = point.counts(g);
      for (int r = 0; r < kReasons; ++r) totals[g].reasons[r] += c.reasons[r];
      totals[g].runs += c.runs;
      std::string line = group_json(g, c);
      line += ", \"metrics\": {";
      auto& s = stats_csv[g]->stream();
      s << points;
      for (const double v : grid) s << ',' << csv_number(v);
      s << ',' << c.runs << ',' << c.not_completed();
      for (std::size_t m = 0; m < nm; ++m) {
        const MetricStats& ms = point.stats(g, m);
        const std::vector<double> values = stat_values(ms);
        line += fmt::format("{}{}: {{", m ? ", " : "", json_string(d.metrics[m]));
        for (std::size_t k = 0; k < values.size(); ++k) {
          line += fmt::format("{}\"{}\": {}", k ? ", " : "", kStatNames[k], json_number(values[k]));
          s << ',' << csv_number(values[k]);
        }
        line += "}";
        MetricRanges& r = ranges[g * nm + m];
        r.min_max.add(ms.stats.min);
        r.min_max.add(ms.stats.max);
        r.band.add(ms.stats.p5);
        r.band.add(ms.stats.p95);
        r.p50.add(ms.stats.p50);
        r.undefined += ms.undefined;
        r.completed += ms.undefined + ms.stats.n;
      }
      s << '\n';
      o << (g ? ",\n      " : "\n      ") << line << "}}";
    }
    o << "\n    ]}";
    if (kept.size() < kSummaryPoints) {
      Kept k{grid, {}, {}};
      for (std::size_t g = 0; g < d.groups.size(); ++g) {
        k.counts.push_back(point.counts(g));
        for (std::size_t m = 0; m < nm; ++m) k.stats.push_back(point.stats(g, m));
      }
      kept.push_back(std::move(k));
    }
    // A Monte Carlo sweep without a grid: the sorted values, for the empirical CDFs.
    if (d.samples > 0 && d.axis_keys.empty()) write_cdfs();
    point.clear();
    ++points;
  }

  // cdf-<group>.csv: per metric its sorted values x_1 <= ... <= x_n, log10 of them and the
  // fraction of completed runs whose value is <= each, i / (n + undefined), after a first
  // row (x_1, 0) where the steps start; a metric with fewer values than rows is padded with
  // nan.
  void write_cdfs() {
    for (std::size_t g = 0; g < d.groups.size(); ++g) {
      const std::string name = "cdf-" + d.group_stems[g] + ".csv";
      report::OutputFile f(dir / name);
      auto& o = f.stream();
      std::size_t rows = 0;
      for (std::size_t m = 0; m < d.metrics.size(); ++m) {
        o << (m ? "," : "") << d.metrics[m] << ',' << d.metrics[m] << ".log10," << d.metrics[m]
          << ".F";
        rows = std::max(rows, point.values(g, m).size() + 1);
      }
      o << '\n';
      std::string line;
      for (std::size_t i = 0; i < rows; ++i) {
        line.clear();
        for (std::size_t m = 0; m < d.metrics.size(); ++m) {
          const auto& v = point.values(g, m);
          // Of the completed runs: an undefined value (never settled, never reached) is
          // above every x, so the curve ends at the defined fraction.
          const double completed = static_cast<double>(v.size() + point.stats(g, m).undefined);
          if (m) line += ',';
          if (!v.empty() && i <= v.size()) {
            const double x = v[i == 0 ? 0 : i - 1];
            report::append_number(line, x);
            line += ',';
            report::append_number(line, x > 0 ? std::log10(x) : std::nan(""));
            line += ',';
            report::append_number(line, static_cast<double>(i) / completed);
          } else {
            line += "nan,nan,nan";
          }
        }
        o << line << '\n';
      }
      f.commit();
    }
  }

  void commit() {
    auto& o = json.stream();
    o << "\n  ],\n  \"controllers\": [";
    for (std::size_t g = 0; g < d.groups.size(); ++g)
      o << (g ? "," : "") << "\n    " << group_json(g, totals[g]) << "}";
    o << "\n  ]\n}\n";
    json.commit();
    for (auto& f : stats_csv) f->commit();
  }

  std::vector<std::string> draw_figures(std::string& message, bool& ok) {
    return draw_sweep_figures({dir, d, ranges, totals, kept.front().stats}, message, ok);
  }

  void write_summary(const std::vector<std::string>& figures) {
    report::OutputFile f(dir / "summary.md");
    auto& o = f.stream();
    const std::size_t nm = d.metrics.size();
    o << "# " << d.scenario << ": sweep\n\n" << d.runs << " runs";
    if (!d.axis_keys.empty()) {
      o << ": the grid";
      for (std::size_t a = 0; a < d.axis_keys.size(); ++a)
        o << (a ? " x " : " ") << d.axis_keys[a] << " (" << d.axis_values[a].size() << " values)";
    }
    if (d.samples > 0) {
      o << (d.axis_keys.empty() ? ": " : ", each point with ") << draws_note(d) << " (seed "
        << d.seed << ") of";
      for (std::size_t v = 0; v < d.varies.size(); ++v)
        o << (v ? ", " : " ") << "`" << d.varies[v] << "`";
    }
    o << ". Controllers:";
    for (std::size_t g = 0; g < d.groups.size(); ++g) o << (g ? ", " : " ") << d.groups[g];
    o << ".\n\n";
    if (d.samples > 0)
      o << "Statistics are over the runs that completed and whose metric is defined (n of "
           "them; `undefined`: completed runs where it is null). sd is the sample standard "
           "deviation; p5, p50, p95 interpolate linearly between order statistics "
           "(docs/sweeps.md). Every grid point is in stats.json.\n\n";
    o << "## Runs that did not complete\n\n| controller | runs | not completed | rate | reasons "
         "|\n|---|---|---|---|---|\n";
    for (std::size_t g = 0; g < d.groups.size(); ++g)
      o << "| " << d.groups[g] << " | " << totals[g].runs << " | " << totals[g].not_completed()
        << " | " << rate_text(totals[g]) << " | " << reasons_text(totals[g]) << " |\n";
    for (std::size_t m = 0; m < nm; ++m) {
      o << "\n## " << d.metrics[m] << " [" << metric_unit(d.metrics[m], d.plot) << "]\n\n";
      if (d.metrics[m] == "reaching_time")
        o << "The first time s is within reaching_level = max(metrics.reaching_tolerance, 2 x "
             "the steady window's max \\|s\\|) (docs/simulation.md, Metrics).\n\n";
      std::string head = "|", rule = "|";
      for (const auto& k : d.axis_keys) head += fmt::format(" {} |", k), rule += "---|";
      if (d.samples > 0) {
        head += " controller | not completed |";
        rule += "---|---|";
        for (const char* s : kStatNames) head += fmt::format(" {} |", s), rule += "---|";
      } else {
        for (const auto& g : d.groups) head += fmt::format(" {} |", g), rule += "---|";
      }
      o << head << '\n' << rule << '\n';
      for (const Kept& k : kept) {
        std::string grid;
        for (const double v : k.grid) grid += fmt::format(" {} |", cell(v));
        if (d.samples > 0) {
          for (std::size_t g = 0; g < d.groups.size(); ++g) {
            o << '|' << grid << ' ' << d.groups[g] << " | " << k.counts[g].not_completed() << " |";
            const MetricStats& s = k.stats[g * nm + m];
            o << ' ' << s.stats.n << " | " << s.undefined << " |";
            const std::vector<double> values = stat_values(s);
            for (std::size_t i = 2; i < values.size(); ++i) o << ' ' << cell(values[i]) << " |";
            o << '\n';
          }
        } else {
          o << '|' << grid;
          for (std::size_t g = 0; g < d.groups.size(); ++g) {
            const MetricStats& s = k.stats[g * nm + m];
            o << ' '
              << (k.counts[g].not_completed() > 0 ? std::string("did not complete")
                                                  : cell(s.stats.p50))
              << " |";
          }
          o << '\n';
        }
      }
      if (static_cast<std::size_t>(points) > kept.size())
        o << "\nThe first " << kept.size() << " of " << points
          << " grid points; stats.json and stats-<controller>.csv have every one.\n";
      const std::string suffix = fmt::format("-{}.png", d.metrics[m]);
      for (const auto& fig : figures)
        if (fig.ends_with(suffix)) o << "\n![" << fig << "](" << fig << ")\n";
    }
    f.commit();
  }
};

SweepReport::SweepReport(fs::path dir, SweepDesign design)
    : impl_(std::make_unique<Impl>(std::move(dir), std::move(design))) {}
SweepReport::~SweepReport() = default;
void SweepReport::add(std::size_t group, const sim::SimStatus& status, const sim::Metrics& m) {
  impl_->point.add(group, status, m);
}
void SweepReport::end_point(const std::vector<double>& grid) { impl_->end_point(grid); }
void SweepReport::commit() { impl_->commit(); }
std::vector<std::string> SweepReport::draw_figures(std::string& message, bool& ok) {
  return impl_->draw_figures(message, ok);
}
void SweepReport::write_summary(const std::vector<std::string>& figures) {
  impl_->write_summary(figures);
}

}  // namespace adrcsm::sweep
