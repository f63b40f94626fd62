// adrcsm tune: its outputs (docs/tuning.md): tune.json, history.csv, summary.md, the
// convergence figure, tuned.toml and the tuned run.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "report/figures.hpp"
#include "report/output_dir.hpp"
#include "run/run.hpp"
#include "scenario/overrides.hpp"
#include "scenario/reader.hpp"
#include "tune/problem.hpp"

namespace adrcsm::tune {
namespace {

namespace fs = std::filesystem;

std::string value_text(double v) { return fmt::format("{}", v); }
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }
std::string cell(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "-"; }

const char* local_name(const TuneSpec& spec) {
  return spec.constraints.empty() ? "BOBYQA" : "COBYLA";
}

long stage_count(const TuneResult& found, const std::string& stage) {
  return std::count_if(found.history.begin(), found.history.end(),
                       [&](const TuneEvaluation& e) { return e.stage == stage; });
}

nlohmann::json evaluation_json(const TuneSpec& spec, const TuneEvaluation& e, std::size_t i) {
  nlohmann::json j{{"evaluation", i},
                   {"stage", e.stage},
                   {"objective", number(e.objective)},
                   {"feasible", e.in_box && e.feasible()},
                   {"failed_draws", e.failed}};
  j["values"] = nlohmann::json::array();
  for (double v : e.values) j["values"].push_back(number(v));
  j["g"] = nlohmann::json::array();
  for (double g : e.g) j["g"].push_back(number(g));
  if (!e.failure.empty()) j["failure"] = e.failure;
  (void)spec;
  return j;
}

nlohmann::json metrics_json(const TuneSpec& spec, const TuneEvaluation& e) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < spec.names.size(); ++i) j[spec.names[i]] = number(e.metrics[i]);
  return j;
}

void write_history(const fs::path& path, const TuneSpec& spec, const TuneResult& found) {
  report::OutputFile f(path);
  auto& o = f.stream();
  o << "evaluation,stage";
  for (const auto& k : spec.keys) o << ',' << k.key;
  o << ",objective";
  for (std::size_t i = 0; i < spec.constraints.size(); ++i) o << ",g" << i + 1;
  o << ",feasible,failed_draws,objective_feasible,objective_infeasible,best_so_far\n";
  double best = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < found.history.size(); ++i) {
    const TuneEvaluation& e = found.history[i];
    const bool feasible = e.in_box && e.feasible();
    if (feasible && !(e.objective >= best)) best = e.objective;
    o << i << ',' << e.stage;
    for (double v : e.values) o << ',' << value_text(v);
    o << ',' << value_text(e.objective);
    for (double g : e.g) o << ',' << value_text(g);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    o << ',' << (feasible ? "true" : "false") << ',' << e.failed << ','
      << value_text(feasible ? e.objective : nan) << ',' << value_text(feasible ? nan : e.objective)
      << ',' << value_text(best) << '\n';
  }
  f.commit();
}

report::FigureResult draw_convergence(const fs::path& dir, const TuneSpec& spec,
                                      const TuneResult& found) {
  report::LinePlot plot;
  plot.name = "convergence";
  plot.title = "adrcsm tune: " + spec.controller + ", " + std::to_string(found.history.size()) +
               " evaluations";
  plot.x_label = "evaluation";
  plot.y_label = "objective: " + spec.objective->text();
  const fs::path csv = dir / "history.csv";
  const bool any_infeasible =
      std::any_of(found.history.begin(), found.history.end(), [](const TuneEvaluation& e) {
        return std::isfinite(e.objective) && !(e.in_box && e.feasible());
      });
  plot.series.push_back({spec.constraints.empty() ? "evaluations" : "feasible evaluations", csv,
                         "evaluation", "objective_feasible", "", "", "points pt 7 ps 0.7"});
  if (any_infeasible)
    plot.series.push_back({spec.constraints.empty() ? "outside the box" : "infeasible", csv,
                           "evaluation", "objective_infeasible", "", "", "points pt 6 ps 0.9"});
  if (found.best)
    plot.series.push_back({"best so far", csv, "evaluation", "best_so_far", "", "", "steps lw 2"});
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& e : found.history)
    if (std::isfinite(e.objective)) lo = std::min(lo, e.objective), hi = std::max(hi, e.objective);
  plot.log_y = lo <= hi && report::use_log_scale(lo, hi, false);
  // Where the local stage starts.
  for (std::size_t i = 0; i < found.history.size(); ++i)
    if (found.history[i].stage == "local") {
      plot.settings.push_back(fmt::format(
          "set arrow from {0}, graph 0 to {0}, graph 1 nohead dt 2 lc rgb 'gray40'", i));
      plot.settings.push_back(
          fmt::format("set label 'local ({})' at {}, graph 0.95 offset 1,0", local_name(spec), i));
      break;
    }
  return report::draw(dir, plot);
}

// `text` for a TOML comment: control characters escaped (scenario::one_line), and a byte
// that is not part of valid UTF-8 written \xHH, as TOML allows valid UTF-8 only.
std::string comment_text(const std::string& text) {
  const std::string line = scenario::one_line(text);
  std::string out;
  auto byte = [&](std::size_t i) {
    return i < line.size() ? static_cast<unsigned char>(line[i]) : 0u;
  };
  for (std::size_t i = 0; i < line.size();) {
    const unsigned c = byte(i);
    // The well-formed UTF-8 sequences (Unicode's Table 3-7): the lead byte fixes the length
    // and the range of the second byte (no overlong forms, no surrogates, nothing past
    // U+10FFFF); later bytes are 80..BF.
    std::size_t n = 0;
    unsigned lo = 0x80, hi = 0xBF;
    if (c < 0x80) {
      n = 1;
    } else if (c >= 0xC2 && c <= 0xDF) {
      n = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    }
    bool valid = n > 0 && i + n <= line.size();
    if (valid && n > 1) valid = byte(i + 1) >= lo && byte(i + 1) <= hi;
    for (std::size_t k = 2; valid && k < n; ++k) valid = (byte(i + k) & 0xC0) == 0x80;
    if (valid) {
      out.append(line, i, n);
      i += n;
    } else {
      out += fmt::format("\\x{:02x}", c);
      ++i;
    }
  }
  return out;
}

// The scenario file with --set and the tuned values, named NAME-tuned.
std::string tuned_toml(const TuneOptions& opt, const TuneSpec& spec,
                       const scenario::ScenarioFile& file, const scenario::Scenario& nominal,
                       const TuneEvaluation& best) {
  toml::table root = scenario::parse(file.path().string());
  for (const auto& s : opt.sets) scenario::apply_override(root, s);
  std::string keys;
  for (std::size_t k = 0; k < spec.keys.size(); ++k) {
    const std::string set = spec.keys[k].key + "=" + value_text(best.values[k]);
    scenario::apply_override(root, set);
    keys += (keys.empty() ? "" : ", ") + spec.keys[k].key + " = " + value_text(best.values[k]);
  }
  root.insert_or_assign("name", nominal.name + "-tuned");
  // A data reference's file is relative to the scenario's directory, which tuned.toml
  // leaves: it names the file by its absolute path.
  if (toml::table* reference = root["reference"].as_table())
    if (const auto data = (*reference)["file"].value<std::string>();
        data && fs::path(*data).is_relative())
      reference->insert_or_assign(
          "file", fs::absolute(file.path().parent_path() / *data).lexically_normal().string());
  // The comment lines echo a file name and the user's objective: each stays one comment
  // line of valid UTF-8 whatever they hold (a newline there would start a key).
  std::ostringstream o;
  o << "# " << comment_text(file.path().filename().string())
    << " tuned by adrcsm tune (tune.json beside this file):\n# " << comment_text(keys)
    << "\n# objective " << comment_text(spec.objective->text()) << " = "
    << value_text(best.objective) << "\n";
  o << root << '\n';
  return o.str();
}

void write_summary(const fs::path& path, const TuneOptions& opt, const TuneSpec& spec,
                   const scenario::Scenario& nominal, const TuneResult& found,
                   const std::string& figure, bool tuned_run) {
  report::OutputFile f(path);
  auto& o = f.stream();
  const TuneEvaluation& start = found.history.front();
  const TuneEvaluation& best = found.history[found.best.value_or(found.closest)];
  o << "# adrcsm tune: " << spec.controller << " on " << nominal.name << "\n\n";
  const long draws = std::max(1L, opt.samples);
  o << "Objective `" << spec.objective->text() << "`";
  if (opt.samples > 0)
    o << ", the " << statistic_key(spec.statistic) << " over " << draws
      << " Monte Carlo draws (the same draws for every evaluation, seed " << opt.seed << ")";
  o << ", minimised over " << spec.keys.size() << " key" << (spec.keys.size() == 1 ? "" : "s")
    << " in " << found.history.size() << " evaluations: 1 of the scenario as given, "
    << stage_count(found, "global") << " global (DIRECT-L), " << stage_count(found, "local")
    << " local (" << local_name(spec) << ").";
  const auto failed =
      std::count_if(found.history.begin(), found.history.end(),
                    [](const TuneEvaluation& e) { return !std::isfinite(e.objective); });
  if (failed > 0) {
    const auto first =
        std::find_if(found.history.begin(), found.history.end(),
                     [](const TuneEvaluation& e) { return !std::isfinite(e.objective); });
    o << ' ' << failed << " failed (no value, not drawn in the figure); the first, evaluation "
      << (first - found.history.begin()) << ": " << first->failure << '.';
  }
  o << "\n\n";
  if (!found.best && spec.constraints.empty())
    o << "**No evaluation had a defined objective**; no tuned.toml is written.\n\n";
  else if (!found.best)
    o << "**No evaluation met every constraint.** The one closest to meeting them is evaluation "
      << found.closest << "; no tuned.toml is written.\n\n";
  else
    o << "Best: evaluation " << *found.best << " (" << best.stage << ").\n\n";
  o << "| key | box | scale | the scenario's | " << (found.best ? "tuned" : "closest") << " |\n";
  o << "|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < spec.keys.size(); ++k)
    o << "| " << spec.keys[k].key << " | [" << value_text(spec.keys[k].lo) << ", "
      << value_text(spec.keys[k].hi) << "] | " << (spec.keys[k].log ? "log" : "linear") << " | "
      << (std::isfinite(start.values[k]) ? value_text(start.values[k]) : "default") << " | "
      << fmt::format("{:.6g}", best.values[k]) << " |\n";
  o << "\n| | objective |";
  for (const auto& c : spec.constraints) o << " `" << c.text << "`: g |";
  o << "\n|---|---|";
  for (std::size_t i = 0; i < spec.constraints.size(); ++i) o << "---|";
  auto row = [&](const char* what, const TuneEvaluation& e) {
    o << "\n| " << what << " | " << cell(e.objective) << " |";
    for (double g : e.g) o << ' ' << cell(g) << (g <= 0 ? " (met)" : " (violated)") << " |";
  };
  row("the scenario's values", start);
  row(found.best ? "tuned" : "closest", best);
  o << "\n";
  if (!spec.constraints.empty())
    o << "\ng is LHS - RHS of a constraint LHS <= RHS (RHS - LHS for >=); it is met when g <= 0.";
  if (start.failed || best.failed)
    o << "\nFailed draws: the scenario's " << start.failed << ", the "
      << (found.best ? "tuned" : "closest") << ' ' << best.failed << " of " << draws << '.';
  o << "\n\n| metric | the scenario's | " << (found.best ? "tuned" : "closest")
    << " |\n|---|---|---|\n";
  for (std::size_t i = 0; i < spec.names.size(); ++i)
    o << "| " << spec.names[i] << " | " << cell(start.metrics[i]) << " | " << cell(best.metrics[i])
      << " |\n";
  if (opt.samples > 0)
    o << "\nThe metrics are each one's " << statistic_key(spec.statistic) << " over the draws.\n";
  if (!figure.empty()) o << "\n![convergence](" << figure << ")\n";
  if (tuned_run)
    o << "\nThe tuned controller's run" << (opt.samples > 0 ? " (the scenario without draws)" : "")
      << ": [tuned/summary.md](tuned/summary.md), with its traces and figures.\n";
  f.commit();
}

// tune.json: what was tuned, how, and every evaluation.
nlohmann::json tune_json(const TuneOptions& opt, const TuneSpec& spec,
                         const scenario::ScenarioFile& file, const scenario::Scenario& nominal,
                         const TuneResult& found) {
  const TuneEvaluation& start = found.history.front();
  const TuneEvaluation* best = found.best ? &found.history[*found.best] : nullptr;
  const TuneEvaluation& shown = found.history[found.best.value_or(found.closest)];
  nlohmann::json j;
  j["scenario"] = nominal.name;
  j["file"] = file.path().string();
  j["controller"] = spec.controller;
  j["feasible"] = best != nullptr;
  j["objective"] = {{"expression", spec.objective->text()},
                    {"value", best ? number(best->objective) : nullptr}};
  j["constraints"] = nlohmann::json::array();
  for (std::size_t i = 0; i < spec.constraints.size(); ++i)
    j["constraints"].push_back({{"expression", spec.constraints[i].text},
                                {"g", number(shown.g[i])},
                                {"met", shown.g[i] <= 0}});
  nlohmann::json values = nlohmann::json::object();
  for (std::size_t k = 0; k < spec.keys.size(); ++k) values[spec.keys[k].key] = shown.values[k];
  j["best"] = best ? values : nlohmann::json(nullptr);
  if (!best) j["closest"] = values;
  j["best_evaluation"] = found.best ? nlohmann::json(*found.best) : nullptr;
  j["evaluations"] = found.history.size();
  j["budget"] = opt.budget;
  j["free"] = nlohmann::json::array();
  for (std::size_t k = 0; k < spec.keys.size(); ++k)
    j["free"].push_back({{"key", spec.keys[k].key},
                         {"lo", spec.keys[k].lo},
                         {"hi", spec.keys[k].hi},
                         {"scale", spec.keys[k].log ? "log" : "linear"},
                         {"scenario", number(spec.start[k])}});
  j["samples"] = opt.samples;
  j["statistic"] = opt.samples > 0 ? nlohmann::json(statistic_key(spec.statistic)) : nullptr;
  j["seed"] = opt.seed;
  j["vary"] = opt.varies;
  j["set"] = opt.sets;
  j["method"] = {{"global", "DIRECT-L (NLopt GN_DIRECT_L)"},
                 {"global_evaluations", stage_count(found, "global")},
                 {"local", std::string(local_name(spec)) + " (NLopt LN_" + local_name(spec) + ")"},
                 {"local_evaluations", stage_count(found, "local")}};
  j["scenario_values"] = evaluation_json(spec, start, 0);
  j["metrics"] = {{"scenario", metrics_json(spec, start)},
                  {best ? "tuned" : "closest", metrics_json(spec, shown)}};
  j["history"] = nlohmann::json::array();
  for (std::size_t i = 0; i < found.history.size(); ++i)
    j["history"].push_back(evaluation_json(spec, found.history[i], i));
  return j;
}

// Why no evaluation met the constraints: the outcome kFailed.
run::Outcome report_infeasible(const TuneOptions& opt, const TuneSpec& spec,
                               const TuneResult& found) {
  const TuneEvaluation& shown = found.history[found.closest];
  std::string why;
  for (std::size_t i = 0; i < spec.constraints.size(); ++i)
    why += fmt::format("; {}: g = {}{}", spec.constraints[i].text, value_text(shown.g[i]),
                       shown.g[i] <= 0 ? " (met)" : " (violated)");
  if (!shown.failure.empty()) why += "; " + shown.failure;
  run::Outcome out;
  out.status = run::Outcome::Status::kFailed;
  if (spec.constraints.empty())
    out.message = fmt::format(
        "no evaluation of {} had a defined objective; the first: {}; no tuned.toml (summary.md "
        "and tune.json in {})",
        found.history.size(), found.history.front().failure, opt.out_dir.string());
  else
    out.message = fmt::format(
        "no evaluation of {} met every constraint; the closest is evaluation {} ({}){}; no "
        "tuned.toml (summary.md and tune.json in {})",
        found.history.size(), found.closest, shown.stage, why, opt.out_dir.string());
  return out;
}

}  // namespace

run::Outcome write_tune_outputs(const TuneOptions& opt, const TuneSpec& spec,
                                const scenario::ScenarioFile& file, const TuneResult& found) {
  const scenario::Scenario nominal = file.load(opt.sets);
  report::OutputDir dir(opt.out_dir);
  const fs::path out = dir.path();
  bool ok = true;
  std::vector<std::string> messages;
  const TuneEvaluation* best = found.best ? &found.history[*found.best] : nullptr;

  write_history(out / "history.csv", spec, found);

  const nlohmann::json j = tune_json(opt, spec, file, nominal, found);
  {
    report::OutputFile f(out / "tune.json");
    f.stream() << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    f.commit();
  }

  bool tuned_run = false;
  if (best) {
    {
      report::OutputFile f(out / "tuned.toml");
      f.stream() << tuned_toml(opt, spec, file, nominal, *best);
      f.commit();
    }
    // tuned.toml must load as written: its run is the tuned controller's.
    scenario::Scenario tuned = scenario::load((out / "tuned.toml").string(), {});
    std::erase_if(tuned.controllers, [&](const auto& c) { return c.name != spec.controller; });
    const run::RunOutcome run = run::run_scenario(tuned, {out / "tuned", opt.figures, true, 1});
    ok = ok && run.ok;
    tuned_run = true;
    if (!run.figure_message.empty()) messages.push_back("tuned run: " + run.figure_message);
  }
  std::string figure;
  if (opt.figures) {
    const report::FigureResult r = draw_convergence(out, spec, found);
    if (r.ok) {
      figure = "convergence.png";
    } else {
      ok = false;
    }
    if (!r.message.empty()) messages.push_back("convergence figure: " + r.message);
  }
  write_summary(out / "summary.md", opt, spec, nominal, found, figure, tuned_run);
  dir.publish();

  run::Outcome outcome = best ? run::Outcome{} : report_infeasible(opt, spec, found);
  for (const auto& m : messages) outcome.warnings.push_back(scenario::one_line(m));
  if (!best) return outcome;
  if (!opt.quiet)
    std::fprintf(stderr, "tune: best %s = %s at evaluation %zu of %zu; results in %s\n",
                 spec.objective->text().c_str(), value_text(best->objective).c_str(), *found.best,
                 found.history.size(), opt.out_dir.c_str());
  if (!ok) outcome.status = run::Outcome::Status::kFailed;  // the warnings say why
  return outcome;
}

}  // namespace adrcsm::tune
