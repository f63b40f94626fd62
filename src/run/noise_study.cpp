#include "noise_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "report/figures.hpp"
#include "report/output_dir.hpp"
#include "run.hpp"

namespace adrcsm::run {
namespace {

std::string num(double v) { return report::number_text(v); }

}  // namespace

std::vector<NoiseStudyRow> noise_study(const scenario::Scenario& sc) {
  std::vector<NoiseStudyRow> rows;
  for (const double sd : sc.noise_study) {
    scenario::Scenario at = sc;
    at.instruments.y_dot.noise = sd;
    for (auto& c : at.controllers)
      scenario::resolve_sampled(c, at.instruments, at.simulation.sample_time);
    const auto results = simulate_scenario(at, nullptr, 1, true);
    for (std::size_t i = 0; i < results.size(); ++i)
      for (const auto& ch : results[i].channels)
        rows.push_back({results[i].name, ch.channel, sd,
                        report::sampled_words(at.controllers[i].sampled), ch.metrics,
                        results[i].status.ok()});
  }
  return rows;
}

void write_noise_study(const std::filesystem::path& out_dir, const scenario::Scenario& sc,
                       const std::vector<NoiseStudyRow>& rows, bool figures,
                       std::vector<std::filesystem::path>& figure_files, std::string& message) {
  if (rows.empty()) return;
  {
    report::OutputFile csv(out_dir / "noise-study.csv");
    auto& o = csv.stream();
    o << "controller,channel,y_dot_noise,sampled";
    for (const char* m : kNoiseStudyMetrics) o << ',' << m;
    o << ",completed\n";
    for (const auto& r : rows) {
      o << r.controller << ',' << r.channel << ',' << num(r.y_dot_noise) << ",\"" << r.sampled
        << '"';
      for (const char* m : kNoiseStudyMetrics) o << ',' << num(report::metric_value(r.metrics, m));
      o << ',' << (r.completed ? "true" : "false") << '\n';
    }
    csv.commit();
  }
  // The figure reads a wide table: the noise level's index (0 has no place on a log axis, so
  // the levels are evenly spaced and labelled) and one tv_u column per controller.
  std::vector<std::string> names;
  for (const auto& r : rows)
    if (r.channel == rows.front().channel &&
        std::find(names.begin(), names.end(), r.controller) == names.end())
      names.push_back(r.controller);
  const auto csv_path = out_dir / "noise-tv-u.csv";
  {
    report::OutputFile csv(csv_path);
    auto& o = csv.stream();
    o << "level";
    for (const auto& n : names) o << ',' << n;
    o << '\n';
    for (std::size_t i = 0; i < sc.noise_study.size(); ++i) {
      o << i;
      for (const auto& n : names)
        for (const auto& r : rows)
          if (r.controller == n && r.channel == rows.front().channel &&
              r.y_dot_noise == sc.noise_study[i])
            o << ',' << num(r.metrics.tv_u);
      o << '\n';
    }
    csv.commit();
  }
  if (!figures) return;
  report::LinePlot plot;
  plot.name = sc.name + "-noise";
  plot.title = "Total variation of u against the rate sensor's noise" +
               (rows.front().channel.empty() ? std::string() : " (" + rows.front().channel + ")");
  plot.x_label = "sd of the y' noise [" + sc.plot.output_unit + "/s]";
  plot.y_label = "tv_u";
  plot.log_y = true;
  std::string tics = "set xtics (";
  for (std::size_t i = 0; i < sc.noise_study.size(); ++i)
    tics += fmt::format("{}'{}' {}", i ? ", " : "", num(sc.noise_study[i]), i);
  plot.settings = {
      tics + ")", "set key below maxrows 4",
      fmt::format("set xrange [-0.3:{}]", static_cast<double>(sc.noise_study.size()) - 0.7)};
  static constexpr std::array<int, 6> kPointTypes{7, 6, 4, 8, 10, 12};
  for (std::size_t i = 0; i < names.size(); ++i)
    plot.series.push_back({.label = names[i],
                           .csv = csv_path,
                           .x_column = "level",
                           .y_column = names[i],
                           .style = fmt::format("linespoints lw 1.5 pt {} ps 0.9 lc {}",
                                                kPointTypes[i % kPointTypes.size()], i + 1)});
  const auto fig = report::draw(out_dir, plot);
  figure_files.insert(figure_files.end(), fig.files.begin(), fig.files.end());
  if (!fig.ok) message = fig.message;
}

}  // namespace adrcsm::run
