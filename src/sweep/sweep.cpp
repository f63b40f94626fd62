// adrcsm sweep: a scenario over a grid of parameter values and/or Monte Carlo draws.
//
// Runs are numbered in a fixed order: the product of the --grid axes (the first axis
// slowest), each repeated --samples times with fresh draws for the --vary keys. Draw j of
// run i comes from a stream seeded by (seed, i) alone, so the rows, their order and their
// bytes do not depend on --jobs (or, with MPI, on the number of ranks).
#include "sweep/sweep.hpp"

#include <fmt/format.h>

#include <cstdarg>
#include <cstdio>
#include <optional>

#include "scenario/overrides.hpp"
#include "scenario/reader.hpp"
#include "sim/random.hpp"
#include "sim/text.hpp"
#include "sweep/parallel.hpp"
#include "sweep/spec.hpp"
#include "sweep/swept_keys.hpp"
#include "sweep/the_sweep.hpp"

namespace adrcsm::sweep {

int detail::Sweep::fail(const char* format, ...) {
  va_list args;
  va_start(args, format);
  outcome_ = run::Outcome::bad_input(sim::vprintf_text(format, args));
  va_end(args);
  return 2;
}

void detail::Sweep::warn(const char* format, ...) {
  va_list args;
  va_start(args, format);
  outcome_.warnings.push_back(sim::vprintf_text(format, args));
  va_end(args);
}

namespace {

// The names of a comma-separated list (or several), in the order given, each once.
std::vector<std::string> split_names(const std::vector<std::string>& given) {
  std::vector<std::string> out;
  for (const std::string& text : given)
    for (std::size_t start = 0;;) {
      const std::size_t comma = text.find(',', start);
      const std::string name = text.substr(start, comma - start);
      if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  return out;
}

}  // namespace

namespace detail {

int Sweep::read_specs() {
  try {
    for (const auto& g : opt_.grids) axes_.push_back(parse_grid(g));
    for (const auto& v : opt_.varies) varies_.push_back(parse_vary(v));
    metrics_ = sweep_metrics(opt_.metrics);
  } catch (const std::exception& e) {
    return fail("%s", scenario::one_line(e.what()).c_str());
  }
  if (axes_.empty() && varies_.empty())
    return fail("nothing to sweep; give --grid and/or --samples with --vary");
  if (!varies_.empty() && opt_.samples < 1) return fail("--vary needs --samples N with N >= 1");
  if (opt_.samples > 0 && varies_.empty()) return fail("--samples needs at least one --vary");
  // The runs: every grid point (first axis slowest) times the Monte Carlo draws.
  draws_ = std::max(1L, opt_.samples);
  try {
    std::vector<long> counts;
    for (const auto& a : axes_) counts.push_back(static_cast<long>(a.values.size()));
    total_ = count_runs(counts, opt_.samples);
  } catch (const BadSpec& e) {
    return fail("%s", e.what());
  }
  return 0;
}

// The file, read once, with the --set overrides alone: its errors are no run's.
int Sweep::read_file() {
  try {
    file_.emplace(opt_.scenario);
    nominal_ = file_->load(opt_.sets);
  } catch (const scenario::ScenarioError& e) {
    return fail("%s", e.what());
  }
  if (nominal_.reaching)
    return fail("%s is a [reaching] scenario; sweep runs closed loops", opt_.scenario.c_str());
  return 0;
}

// Every swept key must be one a run reads, or every run is the nominal one.
int Sweep::check_swept_keys() {
  struct Swept {
    std::string key, spec;
    double probe;  // a value to load it with
  };
  std::vector<Swept> swept;
  for (std::size_t a = 0; a < axes_.size(); ++a)
    swept.push_back({axes_[a].key, "--grid " + opt_.grids[a], axes_[a].values.front()});
  for (std::size_t v = 0; v < varies_.size(); ++v)
    swept.push_back({varies_[v].key, "--vary " + opt_.varies[v],
                     varies_[v].normal ? varies_[v].a : 0.5 * (varies_[v].a + varies_[v].b)});
  for (std::size_t k = 0; k < swept.size(); ++k) {
    const Swept& w = swept[k];
    std::string problem;
    for (std::size_t j = 0; j < k && problem.empty(); ++j)
      if (swept[j].key == w.key) problem = w.key + " is swept already by " + swept[j].spec;
    if (problem.empty()) problem = swept_key_problem(*file_, nominal_, opt_.sets, w.key, w.probe);
    if (!problem.empty())
      return fail("%s: %s", scenario::one_line(w.spec).c_str(), problem.c_str());
  }
  return 0;
}

// Which controllers run: --controllers, else the one whose keys every swept key is, else
// all. A controller left out runs no more than it would show.
int Sweep::choose_controllers() {
  std::vector<std::string> swept_specs, owners;
  for (std::size_t a = 0; a < axes_.size(); ++a) {
    swept_specs.push_back("--grid " + opt_.grids[a]);
    owners.push_back(controller_of(axes_[a].key, nominal_.controllers));
  }
  for (std::size_t v = 0; v < varies_.size(); ++v) {
    swept_specs.push_back("--vary " + opt_.varies[v]);
    owners.push_back(controller_of(varies_[v].key, nominal_.controllers));
  }
  std::vector<std::string> all_names;
  for (const auto& c : nominal_.controllers) all_names.push_back(c.name);
  std::vector<std::string> running;
  if (!opt_.controllers.empty()) {
    running = split_names(opt_.controllers);
    for (const auto& name : running)
      if (std::find(all_names.begin(), all_names.end(), name) == all_names.end())
        return fail("--controllers: no controller named \"%s\"; the scenario has: %s", name.c_str(),
                    scenario::join(all_names).c_str());
    for (std::size_t k = 0; k < owners.size(); ++k)
      if (!owners[k].empty() &&
          std::find(running.begin(), running.end(), owners[k]) == running.end())
        return fail("%s: sweeps a key of %s, which --controllers leaves out",
                    scenario::one_line(swept_specs[k]).c_str(), owners[k].c_str());
  } else if (!owners.empty() && !owners[0].empty() &&
             std::all_of(owners.begin(), owners.end(),
                         [&](const std::string& o) { return o == owners[0]; })) {
    running = {owners[0]};
    if (!opt_.quiet && all_names.size() > 1)
      std::fprintf(stderr,
                   "sweep: every swept key is %s's: runs %s only (--controllers names more)\n",
                   owners[0].c_str(), owners[0].c_str());
  } else {
    running = all_names;
  }
  // In the scenario's order, whatever the order of --controllers.
  std::erase_if(nominal_.controllers, [&](const scenario::ControllerSpec& c) {
    return std::find(running.begin(), running.end(), c.name) == running.end();
  });
  for (const auto& c : nominal_.controllers) running_names_.push_back(c.name);
  return 0;
}

// A grid value or a --set is chosen: one outside its key's range refuses the sweep before
// anything runs (each grid point is loaded once here, then dropped). A random draw outside
// it fails that run alone (completed = false, reason = invalid-draw).
int Sweep::check_grid_values() {
  for (long i = 0; i < total_; i += draws_) {
    try {
      file_->load(run_overrides(i, axes_.size()));
    } catch (const scenario::ScenarioError& e) {
      const std::vector<double> row = run_values(i);
      std::string which;
      for (std::size_t c = 0; c < axes_.size(); ++c)
        which += (which.empty() ? "" : ", ") + columns_[c] + " = " + value_text(row[c]);
      return fail("run %ld (%s): %s", i, which.c_str(), e.what());
    }
  }
  return 0;
}

std::optional<scenario::Scenario> Sweep::load_run(long i, std::string& why) const {
  try {
    scenario::Scenario sc = file_->load(run_overrides(i, columns_.size()));
    std::erase_if(sc.controllers, [&](const scenario::ControllerSpec& c) {
      return std::find(running_names_.begin(), running_names_.end(), c.name) ==
             running_names_.end();
    });
    // A Monte Carlo run draws its own noise; a grid point keeps the scenario's (every point
    // is then compared under the same noise, and is what adrcsm run --set gives).
    if (opt_.samples > 0)
      sc.simulation.seed =
          sim::run_noise_seed(sc.simulation.seed, opt_.seed, static_cast<std::uint64_t>(i));
    return sc;
  } catch (const scenario::ScenarioError& e) {
    const std::string text = e.what();
    why = text.substr(0, text.find('\n'));
    return std::nullopt;
  }
}

std::vector<report::ControllerResult> Sweep::invalid_result(const std::string& why) const {
  std::vector<report::ControllerResult> rows;
  for (const auto& c : nominal_.controllers) {
    report::ControllerResult r;
    r.name = c.name;
    r.status.reason = sim::StopReason::kInvalidDraw;
    r.status.message = why;
    for (const std::string& channel : nominal_.channel_names) r.channels.push_back({channel, {}});
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace detail

using detail::Sweep;

run::Outcome run(const SweepOptions& opt) {
  Sweep sweep(opt);
  if (sweep.prepare() == 0) sweep.finished(sweep.execute());
  return sweep.outcome();
}

}  // namespace adrcsm::sweep
