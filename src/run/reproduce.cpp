#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "run.hpp"

namespace adrcsm::run {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "-";
  return fmt::format("{:.4g}", v);
}

bool is_error_metric(const std::string& m) {
  return m == "steady_error" || m == "e_ave" || m == "e_max";
}

void write_closed_loop(std::ostream& o, const scenario::Scenario& sc, const RunOutcome& run) {
  const double scale = sc.paper_error_unit == "deg" ? 180.0 / std::numbers::pi : 1.0;
  const std::string unit = sc.paper_error_unit == "deg" ? " (errors in degrees)" : "";
  if (!sc.paper_values.empty()) {
    o << "| controller | channel | metric | paper | adrcsm | adrcsm / paper |\n"
         "|---|---|---|---|---|---|\n";
    for (const auto& r : run.results) {
      for (std::size_t c = 0; c < r.channels.size(); ++c) {
        const std::string& ch = r.channels[c].channel;
        const std::string key = ch.empty() ? r.name : r.name + "." + ch;
        const auto it = sc.paper_values.find(key);
        if (it == sc.paper_values.end()) continue;
        for (const auto& [metric, paper] : it->second) {
          // The paper's convergence time has no stated definition: ours beside it is the
          // settling time in the scenario's band, and their ratio means nothing (simulation.md).
          const bool undefined = metric == "convergence_time";
          double ours =
              report::metric_value(r.channels[c].metrics, undefined ? "settling_time" : metric);
          if (is_error_metric(metric)) ours *= scale;
          o << "| " << r.name << " | " << (ch.empty() ? "-" : ch) << " | "
            << (undefined ? "convergence_time (paper) / settling_time (adrcsm)" : metric) << unit
            << " | " << num(paper) << " | " << num(ours) << " | "
            << (paper != 0 && !undefined ? num(ours / paper) : "-") << " |\n";
        }
      }
    }
    o << '\n';
  }
  const std::vector<std::string> shown{"steady_error",  "settling_time", "iau",
                                       "tv_u",          "e_ave",         "e_max",
                                       "reaching_time", "reaching_level"};
  o << "adrcsm, every controller" << (scale != 1.0 ? " (errors in rad)" : "") << ":\n\n"
    << "| controller |";
  const double band = run.results.empty() ? std::nan("") : run.results.front().band;
  for (const auto& m : shown)
    o << ' ' << report::metric_heading(m, band, sc.metrics.reaching_tolerance) << " |";
  o << "\n|---|";
  for (std::size_t i = 0; i < shown.size(); ++i) o << "---|";
  o << '\n';
  for (const auto& r : run.results)
    for (const auto& ch : r.channels) {
      o << "| " << r.name << (ch.channel.empty() ? "" : " (" + ch.channel + ")") << " |";
      for (const auto& m : shown) o << ' ' << num(report::metric_value(ch.metrics, m)) << " |";
      o << '\n';
    }
  o << "\nAll metrics: [" << sc.name << "/summary.md](" << sc.name << "/summary.md).\n\n";
  for (const auto& r : run.results)
    if (!r.status.ok()) o << "**" << r.name << " stopped early:** " << r.status.message << "\n\n";
}

// The band study's table (computed / simulated band of s) and the scenario's targets.
void write_sampling(std::ostream& o, const scenario::Scenario& sc, const RunOutcome& run) {
  if (!run.band_study.empty()) {
    o << "Band of s once settled at each sample time T: computed for the loop's nominal "
         "one-step map under zero-order hold, s[k+1] = s[k] - (c1 T)^2/2 e2[k] + T (1 + c1 T/2) "
         "law(s[k]), from the run's first s and e2 (`adrcsm band --c1`; 0: it lands on the "
         "surface) / seen in the run (max |s| over the steady window). Data: ["
      << sc.name << "/band-study.csv](" << sc.name << "/band-study.csv).\n\n| controller |";
    for (const double T : sc.band_study) o << " T = " << num(T) << " s |";
    o << "\n|---|";
    for (std::size_t i = 0; i < sc.band_study.size(); ++i) o << "---|";
    o << '\n';
    for (const auto& spec : sc.controllers) {
      o << "| " << spec.name << " |";
      for (const double T : sc.band_study)
        for (const auto& r : run.band_study)
          if (r.controller == spec.name && r.sample_time == T && r.channel.empty())
            o << ' ' << (r.computed == 0 ? std::string("0") : num(r.computed)) << " / "
              << num(r.simulated) << " |";
      o << '\n';
    }
    o << '\n';
  }
  if (!run.noise_study.empty()) {
    o << "Noise study: every controller again with Gaussian noise of sd sigma on the measured "
         "y' (sensor.y_dot.noise; the rest of [sensor] as in the scenario), the sampled-safe "
         "rule's kappa and layer resolved for each sigma. Data: ["
      << sc.name << "/noise-study.csv](" << sc.name << "/noise-study.csv).\n\n";
    const std::string first = run.noise_study.front().channel;
    for (const char* metric : kNoiseStudyMetrics) {
      o << "| " << report::metric_heading(metric, std::nan(""), sc.metrics.reaching_tolerance)
        << " |";
      for (const double sd : sc.noise_study) o << " sigma = " << num(sd) << " |";
      o << "\n|---|";
      for (std::size_t i = 0; i < sc.noise_study.size(); ++i) o << "---|";
      o << '\n';
      for (const auto& spec : sc.controllers) {
        o << "| " << spec.name << " |";
        for (const double sd : sc.noise_study)
          for (const auto& r : run.noise_study)
            if (r.controller == spec.name && r.y_dot_noise == sd && r.channel == first)
              o << ' ' << num(report::metric_value(r.metrics, metric)) << " |";
        o << '\n';
      }
      o << '\n';
    }
  }
  if (sc.targets.empty()) return;
  auto value = [&](const std::string& name, const std::string& metric) {
    for (const auto& r : run.results)
      if (r.name == name && !r.channels.empty())
        return report::metric_value(r.channels.front().metrics, metric);
    return std::nan("");
  };
  o << "Targets at T = " << num(sc.simulation.sample_time)
    << " s:\n\n| ratio | value | bound | met |\n|---|---|---|---|\n";
  for (const auto& t : sc.targets) {
    const double ratio = value(t.controller, t.metric) / value(t.reference, t.metric);
    o << "| " << t.metric << "(" << t.controller << ") / " << t.metric << "(" << t.reference
      << ") | " << num(ratio) << " | <= " << num(t.at_most) << " | "
      << (ratio <= t.at_most ? "yes" : (std::isfinite(ratio) ? "**no**" : "**not computed**"))
      << " |\n";
  }
  o << '\n';
  // Each reaching time is measured at its own controller's level: say both.
  for (const auto& t : sc.targets)
    if (t.metric == "reaching_time")
      o << "reaching_time(" << t.controller << ") is at reaching_level "
        << num(value(t.controller, "reaching_level")) << ", reaching_time(" << t.reference
        << ") at " << num(value(t.reference, "reaching_level")) << ".\n\n";
}

void write_reaching(std::ostream& o, const RunOutcome& run) {
  o << "| law | closed form [s] | numeric, Boost.Odeint [s] | difference [s] |\n"
       "|---|---|---|---|\n";
  for (const auto& r : run.reaching) {
    const std::string a = closed_form_text(r);
    const std::string n = numeric_text(r);
    const std::string d = r.kind == ReachKind::kFinite && r.numeric
                              ? fmt::format("{:.2e}", *r.numeric - r.analytic)
                              : "-";
    o << "| " << r.name << " | " << a << " | " << n << " | " << d << " |\n";
  }
  o << fmt::format("\nTheorem 1 constant C = {:.10f} (the paper states 1.0507).\n\n",
                   brl_constant());
}

}  // namespace

int reproduce(const std::filesystem::path& scenario_dir, const std::filesystem::path& out_dir,
              bool quiet) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(scenario_dir, ec), end; !ec && it != end;
       it.increment(ec))
    if (it->path().extension() == ".toml") files.push_back(it->path());
  if (ec) {
    std::fprintf(stderr, "reproduce: cannot read the scenario folder %s: %s\n",
                 scenario_dir.string().c_str(), ec.message().c_str());
    return 2;
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "reproduce: no scenario files (*.toml) in %s\n",
                 scenario_dir.string().c_str());
    return 2;
  }
  // Every scenario is loaded before any runs: a bad file, or two scenarios of one name (one
  // output folder), is an error before the work, not after it.
  std::vector<scenario::Scenario> scenarios;
  std::map<std::string, std::filesystem::path> file_of;
  for (const auto& file : files) {
    try {
      scenarios.push_back(scenario::load(file));
    } catch (const scenario::ScenarioError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    const std::string& name = scenarios.back().name;
    if (const auto [at, fresh] = file_of.emplace(name, file); !fresh) {
      std::fprintf(stderr,
                   "reproduce: %s: name = \"%s\" is the name of %s too; each scenario writes "
                   "into the folder of its name, so names must differ\n",
                   file.string().c_str(), scenario::one_line(name).c_str(),
                   at->second.string().c_str());
      return 2;
    }
  }
  report::OutputDir dir(out_dir);
  report::OutputFile md(dir.path() / "report.md");
  auto& o = md.stream();
  o << "# Reproduction of Zhang, Wu, Shi and Dong (Electronics 11(15) 2392, 2022)\n\n"
       "Generated by `adrcsm reproduce` from the scenarios in `scenarios/paper/`. Every number "
       "in the adrcsm column is computed by this run; the paper's column is what the paper "
       "states. docs/reproduction.md explains the readings made and the differences.\n\n";
  bool ok = true;
  for (const auto& sc : scenarios) {
    if (!quiet) std::fprintf(stderr, "reproduce: %s\n", sc.name.c_str());
    const RunOutcome run = run_scenario(sc, {dir.path() / sc.name, true, quiet, 1});
    ok = ok && run.ok;
    o << "## " << sc.name << "\n\n";
    if (!sc.description.empty()) o << sc.description << "\n\n";
    if (!sc.paper_source.empty()) o << "Paper: " << sc.paper_source << ".\n\n";
    if (sc.reaching) {
      write_reaching(o, run);
    } else {
      write_closed_loop(o, sc, run);
      write_sampling(o, sc, run);
    }
    for (const auto& f : run.figures)
      if (f.size() > 4 && f.substr(f.size() - 4) == ".png")
        o << "![" << f << "](" << sc.name << "/" << f << ")\n";
    if (!run.figure_message.empty()) o << "\nFigures: " << run.figure_message << "\n";
    o << "\n";
  }
  md.commit();
  dir.publish();
  if (!quiet)
    std::fprintf(stderr, "reproduce: wrote %s\n", (out_dir / "report.md").string().c_str());
  return ok ? 0 : 1;
}

}  // namespace adrcsm::run
