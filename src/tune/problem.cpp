#include "tune/problem.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "run/run.hpp"
#include "scenario/overrides.hpp"
#include "scenario/reader.hpp"
#include "sweep/sweep.hpp"
#include "sweep/swept_keys.hpp"

namespace adrcsm::tune {
namespace {

// The key as the loader names it (controller[4].c1 for controller.BRL.c1), so that two
// spellings of one key are one key; the key itself where it names nothing.
std::string resolved(const toml::table& root, const std::string& key) {
  toml::table copy = root;
  try {
    return scenario::apply_override(copy, key + "=0");
  } catch (const scenario::ScenarioError&) {
    return key;
  }
}

// The value the file (with --set) gives `key`, NaN when it gives none (the default).
double value_in_file(const toml::table& root, const std::string& key) {
  const auto node = root.at_path(resolved(root, key));
  if (const auto v = node.value<double>()) return *v;
  return std::numeric_limits<double>::quiet_NaN();
}

// The controller every --free key belongs to, "" where one belongs to none or they belong
// to several (or one does not parse: the loop below says why once a controller is named).
std::string free_keys_owner(const std::vector<std::string>& frees,
                            const scenario::Scenario& nominal) {
  std::string owner;
  for (const auto& text : frees) {
    std::string of;
    try {
      of = sweep::controller_of(parse_free(text).key, nominal.controllers);
    } catch (const std::exception&) {
      return "";
    }
    if (of.empty() || (!owner.empty() && of != owner)) return "";
    owner = of;
  }
  return owner;
}

// spec.controller: the one --controller names, the scenario's only one, or the one every
// free key belongs to; an error, or "".
std::string choose_controller(const TuneOptions& opt, const scenario::Scenario& nominal,
                              TuneSpec& spec) {
  std::vector<std::string> controllers;
  for (const auto& c : nominal.controllers) controllers.push_back(c.name);
  if (opt.controller.empty()) {
    // The scenario's only controller, or the one every free key belongs to.
    std::string owner = controllers.size() == 1 ? controllers.front() : "";
    if (owner.empty() && !opt.frees.empty()) {
      owner = free_keys_owner(opt.frees, nominal);
    }
    if (owner.empty())
      return fmt::format(
          "--controller: the scenario has {} controllers ({}); name the one to tune, or free "
          "keys of one of them",
          controllers.size(), scenario::join(controllers));
    spec.controller = owner;
  } else {
    if (std::find(controllers.begin(), controllers.end(), opt.controller) == controllers.end())
      return "--controller " + opt.controller + ": no controller named \"" + opt.controller +
             "\"; the scenario has: " + scenario::join(controllers);
    spec.controller = opt.controller;
  }
  return "";
}

// The --free keys into spec.keys, each checked at its box's ends, middle and a value between;
// an error, or "".
std::string add_free_keys(const TuneOptions& opt, const scenario::ScenarioFile& file,
                          const scenario::Scenario& nominal, const toml::table& root,
                          TuneSpec& spec) {
  for (const auto& text : opt.frees) {
    const FreeKey k = parse_free(text);
    const std::string where = "--free " + scenario::one_line(text);
    for (std::size_t j = 0; j < spec.keys.size(); ++j)
      if (resolved(root, spec.keys[j].key) == resolved(root, k.key))
        return where + ": " + k.key + " is free already by --free " + spec.key_specs[j];
    if (std::string p = sweep::swept_key_problem(file, nominal, opt.sets, k.key, k.lo); !p.empty())
      return where + ": " + p;
    if (const std::string owner = sweep::controller_of(k.key, nominal.controllers);
        !owner.empty() && owner != spec.controller)
      return where + ": a key of controller " + owner + "; the tuned one is " + spec.controller;
    // Every value of the box must be one the key takes: its ends, its middle and a value
    // between that no integer key takes (1/pi of the way).
    for (const double u : {0.0, 0.5, 1.0, 0.3183098861837907}) {
      std::vector<std::string> sets = opt.sets;
      sets.push_back(k.key + "=" + fmt::format("{}", k.value_at(u)));
      try {
        file.load(sets);
      } catch (const scenario::ScenarioError& e) {
        return where + ": at " + k.key + " = " + fmt::format("{}", k.value_at(u)) + ": " + e.what();
      }
    }
    spec.keys.push_back(k);
    spec.key_specs.push_back(text);
    spec.start.push_back(value_in_file(root, k.key));
  }
  return "";
}

// The --vary keys into spec.varies; an error, or "".
std::string add_varies(const TuneOptions& opt, const scenario::ScenarioFile& file,
                       const scenario::Scenario& nominal, const toml::table& root, TuneSpec& spec) {
  for (const auto& text : opt.varies) {
    const sweep::Vary v = sweep::parse_vary(text);
    const std::string where = "--vary " + scenario::one_line(text);
    for (std::size_t j = 0; j < spec.keys.size(); ++j)
      if (resolved(root, spec.keys[j].key) == resolved(root, v.key))
        return where + ": " + v.key + " is free already by --free " + spec.key_specs[j];
    for (const auto& w : spec.varies)
      if (resolved(root, w.key) == resolved(root, v.key))
        return where + ": " + v.key + " is varied already";
    if (const std::string owner = sweep::controller_of(v.key, nominal.controllers);
        !owner.empty() && owner != spec.controller)
      return where + ": a key of controller " + owner + ", which does not run (the tuned one is " +
             spec.controller + ")";
    const double probe = v.normal ? v.a : 0.5 * (v.a + v.b);
    if (std::string p = sweep::swept_key_problem(file, nominal, opt.sets, v.key, probe); !p.empty())
      return where + ": " + p;
    spec.varies.push_back(v);
  }
  return "";
}

// The budget against the free keys and the limit of runs; an error, or "".
std::string check_budget(const TuneOptions& opt, const TuneSpec& spec) {
  const long n = static_cast<long>(spec.keys.size()), least = 2 * n + 2;
  if (opt.budget < least)
    return fmt::format(
        "--budget {}: {} free key{} need at least 2 n + 2 = {} evaluations (the scenario's own "
        "values, then DIRECT-L's first 2 n + 1 points)",
        opt.budget, n, n == 1 ? "" : "s", least);
  const long draws = std::max(1L, opt.samples);
  if (opt.budget > sweep::kMaxSweepRuns / draws)
    return fmt::format(
        "--budget {} x --samples {}: more than {} simulations, the limit of one tune (and of "
        "one sweep)",
        opt.budget, draws, sweep::kMaxSweepRuns);
  return "";
}

}  // namespace

std::string make_spec(const TuneOptions& opt, const scenario::ScenarioFile& file,
                      const scenario::Scenario& nominal, TuneSpec& spec) {
  if (std::string problem = choose_controller(opt, nominal, spec); !problem.empty()) return problem;
  try {
    if (opt.frees.empty())
      return "nothing to tune; give --free KEY=LO:HI, e.g. --free controller." + spec.controller +
             ".c1=3:300";
    toml::table root = scenario::parse(file.path().string());
    for (const auto& s : opt.sets) scenario::apply_override(root, s);
    if (std::string problem = add_free_keys(opt, file, nominal, root, spec); !problem.empty())
      return problem;
    if (std::string problem = add_varies(opt, file, nominal, root, spec); !problem.empty())
      return problem;
    if (!spec.varies.empty() && opt.samples < 1) return "--vary needs --samples N with N >= 1";
    if (opt.samples > 0 && spec.varies.empty()) return "--samples needs at least one --vary";
    if (!opt.statistic.empty()) {
      if (opt.samples < 1)
        return "--statistic " + scenario::one_line(opt.statistic) +
               ": needs --samples and --vary; one simulation an evaluation has no statistic";
      spec.statistic = parse_statistic(opt.statistic);
    }
    for (const std::string& name : nominal.channel_names)
      spec.channels.push_back(nominal.channel_names.size() > 1 ? name : "");
    spec.names = formula_names(spec.channels);
    if (opt.objective.empty())
      return "give --objective, a formula in the metric names to minimise, e.g. \"itae + "
             "1e-4*tv_u\"; the names are " +
             scenario::join(spec.names);
    spec.objective = parse_objective(opt.objective, spec.names);
    for (const auto& c : opt.constraints)
      spec.constraints.push_back(parse_constraint(c, spec.names));
  } catch (const sweep::BadSpec& e) {
    return e.what();
  } catch (const scenario::ScenarioError& e) {
    return e.what();
  }
  return check_budget(opt, spec);
}

StagePlan stage_plan(long budget, std::size_t keys) {
  const long n = static_cast<long>(keys), rest = budget - 1;
  const long local = std::max(2 * n + 3, std::lround(0.4 * static_cast<double>(rest)));
  if (rest - local < 2 * n + 1) return {rest, 0};
  return {rest - local, local};
}

std::optional<std::size_t> pick_best(const std::vector<TuneEvaluation>& history) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < history.size(); ++i) {
    const TuneEvaluation& e = history[i];
    if (e.in_box && e.feasible() && (!best || e.objective < history[*best].objective)) best = i;
  }
  return best;
}

std::size_t closest(const std::vector<TuneEvaluation>& history) {
  if (history.empty()) return 0;
  const std::size_t m = history.front().g.size();
  std::vector<double> scale(m, 0.0);
  for (const auto& e : history)
    for (std::size_t i = 0; i < m; ++i)
      if (std::isfinite(e.g[i])) scale[i] = std::max(scale[i], std::abs(e.g[i]));
  std::size_t pick = 0;
  double least = std::numeric_limits<double>::infinity();
  bool found = false;
  for (std::size_t k = 0; k < history.size(); ++k) {
    const TuneEvaluation& e = history[k];
    if (!e.in_box) continue;
    double v = std::isfinite(e.objective) ? 0.0 : static_cast<double>(m) + 1.0;
    for (std::size_t i = 0; i < m; ++i)
      v += !std::isfinite(e.g[i]) ? 1.0 : e.g[i] > 0 ? e.g[i] / scale[i] : 0.0;
    if (!found || v < least) {
      pick = k;
      least = v;
      found = true;
    }
  }
  return pick;
}

}  // namespace adrcsm::tune
