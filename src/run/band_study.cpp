#include "band_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "report/figures.hpp"
#include "report/output_dir.hpp"
#include "report/writers.hpp"
#include "scenario/factories.hpp"

namespace adrcsm::run {
namespace {

std::string num(double v) { return report::number_text(v); }

}  // namespace

std::vector<BandStudyRow> band_study(const scenario::Scenario& sc) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  std::vector<BandStudyRow> rows;
  const auto reference = scenario::make_reference(sc.reference);
  for (const double T : sc.band_study) {
    sim::SimConfig config = sc.simulation;
    config.sample_time = T;
    config.record_e3 = false;
    const long n = sim::sample_count(config);
    const double end = static_cast<double>(n - 1) * T;
    const double from = end - sc.metrics.steady_window;
    for (scenario::ControllerSpec spec : sc.controllers) {
      // The sampled-safe rule's layer depends on T (a differenced or filtered rate).
      scenario::resolve_sampled(spec, sc.instruments, T);
      auto plant = scenario::make_plant(sc);
      const auto io = scenario::make_instruments(sc, *plant);
      const auto owned = scenario::make_controllers(spec, *plant);
      std::vector<sim::AnyController*> controllers;
      for (const auto& c : owned) controllers.push_back(c.get());
      const auto nc = static_cast<std::size_t>(plant->channels());
      std::vector<double> s0(nc, kNan), e20(nc, kNan), seen(nc, 0.0);
      const sim::SimStatus st = sim::simulate(
          *plant, *reference, controllers, config,
          [&](int c, const sim::TraceRow& r) {
            const auto i = static_cast<std::size_t>(c);
            if (std::isnan(s0[i])) {
              s0[i] = r.s;
              e20[i] = r.e2;
            }
            if (r.t >= from) seen[i] = std::max(seen[i], std::abs(r.s));
          },
          {}, io.get());
      for (std::size_t c = 0; c < nc; ++c) {
        // The loop's one-step map (zero-order hold, this controller's c1) from the first
        // sample's s and e2.
        const bool started = std::isfinite(s0[c]) && std::isfinite(e20[c]);
        const auto band =
            sim::sampled_band(spec.law, spec.sampled, {T, spec.params.c1, started ? e20[c] : 0.0},
                              0.0, started ? s0[c] : 0.0);
        rows.push_back({spec.name, plant->channel_name(static_cast<int>(c)), T, band.band,
                        settling_key(band.settling), st.ok() ? seen[c] : kNan, st.ok()});
      }
    }
  }
  return rows;
}

void write_band_study(const std::filesystem::path& out_dir, const scenario::Scenario& sc,
                      const std::vector<BandStudyRow>& rows, bool figures,
                      std::vector<std::filesystem::path>& figure_files, std::string& message) {
  if (rows.empty()) return;
  {
    report::OutputFile csv(out_dir / "band-study.csv");
    auto& o = csv.stream();
    o << "controller,channel,sample_time,computed_band,settling,simulated_band,completed\n";
    for (const auto& r : rows) {
      o << r.controller << ',' << r.channel << ',' << num(r.sample_time) << ',' << num(r.computed)
        << ',' << r.settling << ',' << num(r.simulated) << ',' << (r.completed ? "true" : "false")
        << '\n';
    }
    csv.commit();
  }
  // The figures read a wide table: one column per controller and kind; a band of 0 (the map
  // reaches the surface) has no place on a log axis and is left out (NaN).
  std::vector<std::string> names;
  for (const auto& r : rows)
    if (r.channel.empty() && std::find(names.begin(), names.end(), r.controller) == names.end())
      names.push_back(r.controller);
  {
    report::OutputFile csv(out_dir / "band-vs-T.csv");
    auto& o = csv.stream();
    o << "sample_time";
    for (const auto& n : names) o << ',' << n << "-computed," << n << "-simulated";
    o << '\n';
    for (const double T : sc.band_study) {
      o << num(T);
      for (const auto& n : names)
        for (const auto& r : rows)
          if (r.controller == n && r.channel.empty() && r.sample_time == T) {
            o << ',' << num(r.computed > 0 ? r.computed : std::nan("")) << ','
              << num(r.simulated > 0 ? r.simulated : std::nan(""));
          }
      o << '\n';
    }
    csv.commit();
  }
  if (!figures || names.empty()) return;
  for (const bool safe : {false, true}) {
    report::LinePlot plot;
    plot.name = sc.name + (safe ? "-band-safe" : "-band");
    plot.title = safe ? "Band of s vs T, sampled-safe and implicit laws (simulated; computed 0)"
                      : "Band of s vs T, laws as published (lines: the zoh map; points: the runs)";
    plot.x_label = "sample time T [s]";
    plot.y_label = "band: max |s| once settled";
    const auto [lo, hi] = std::minmax_element(sc.band_study.begin(), sc.band_study.end());
    plot.settings = {"set logscale xy", "set format y '%.0e'", "set key below maxrows 4",
                     fmt::format("set xrange [{:g}:{:g}]", *lo / 1.5, *hi * 1.5)};
    // A filled circle, then open shapes: laws whose simulated bands coincide (the
    // sampled-safe laws that settle on the same deadbeat orbit) stay visible.
    static constexpr std::array<int, 6> kPointTypes{7, 6, 4, 8, 10, 12};
    int colour = 0;
    for (std::size_t i = 0; i < sc.controllers.size(); ++i) {
      const auto& spec = sc.controllers[i];
      if (spec.sampled.active() != safe ||
          std::find(names.begin(), names.end(), spec.name) == names.end())
        continue;
      ++colour;
      const auto csv = out_dir / "band-vs-T.csv";
      if (!safe)
        plot.series.push_back({.label = spec.name + " computed",
                               .csv = csv,
                               .x_column = "sample_time",
                               .y_column = spec.name + "-computed",
                               .style = fmt::format("lines lw 1.5 lc {}", colour)});
      plot.series.push_back(
          {.label = spec.name + " simulated",
           .csv = csv,
           .x_column = "sample_time",
           .y_column = spec.name + "-simulated",
           .style = fmt::format("points pt {} ps 0.8 lc {}",
                                kPointTypes[(colour - 1) % kPointTypes.size()], colour)});
    }
    if (plot.series.empty()) continue;
    const auto fig = report::draw(out_dir, plot);
    figure_files.insert(figure_files.end(), fig.files.begin(), fig.files.end());
    if (!fig.ok) message = fig.message;
  }
}

}  // namespace adrcsm::run
