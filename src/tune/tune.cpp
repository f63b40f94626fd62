// adrcsm tune: the problem, its evaluations and the search.
//
// The search runs over the unit cube, one coordinate a free key (FreeKey::value_at). After
// evaluation 0, the scenario as given, a global stage (NLopt's DIRECT-L on a merit that puts
// every feasible point before every infeasible one: Search::merit) and a local stage from
// the best point so far (BOBYQA, or COBYLA on the constraints) share the budget. Every evaluation
// is a simulation, or --samples draws of one reduced by --statistic; the draws are the same for
// every evaluation (draw j comes from the stream (seed, j)), so the objective is a deterministic
// function of the gains and the search does not chase sampling noise. NLopt asks for one point at a
// time, so --jobs runs the draws of an evaluation in parallel; the results and their order do not
// depend on it.
#include "tune/tune.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <nlopt.hpp>
#include <numbers>
#include <optional>

#include "run/progress.hpp"
#include "run/run.hpp"
#include "scenario/reader.hpp"
#include "sim/random.hpp"
#include "sweep/parallel.hpp"
#include "sweep/swept_keys.hpp"
#include "tune/problem.hpp"
#include "tune/spec.hpp"

namespace adrcsm::tune {

bool TuneEvaluation::feasible() const {
  if (!std::isfinite(objective)) return false;
  return std::all_of(g.begin(), g.end(), [](double v) { return v <= 0; });
}

namespace {

std::string value_text(double v) { return fmt::format("{}", v); }

// The progress line: evaluations done and the best value so far.
class TuneProgress {
 public:
  TuneProgress(long total, bool quiet) : line_("tune", total, quiet) {}
  void end() { line_.end(); }
  void show(long done, const std::optional<double>& best) {
    line_.show(done, "evaluations, best " +
                         (best ? fmt::format("{:.6g}", *best) : std::string("none feasible yet")));
  }

 private:
  run::ProgressLine line_;
};

// Evaluates points: the draws of each, simulated on `jobs` threads, reduced.
class Evaluator {
 public:
  Evaluator(const scenario::ScenarioFile& file, const TuneOptions& opt, const TuneSpec& spec)
      : file_(file), opt_(opt), spec_(spec) {}

  // The free keys at `values` (none: the scenario as given).
  TuneEvaluation evaluate(const std::optional<std::vector<double>>& values) const {
    std::vector<std::string> base = opt_.sets;
    if (values)
      for (std::size_t k = 0; k < spec_.keys.size(); ++k)
        base.push_back(spec_.keys[k].key + "=" + value_text((*values)[k]));
    const long draws = std::max(1L, opt_.samples);
    const auto results = sweep::run_all(draws, opt_.jobs, [&](long j) {
      std::vector<std::string> sets = base;
      sim::SplitMix64 s = sim::stream_for(opt_.seed, static_cast<std::uint64_t>(j));
      for (const auto& v : spec_.varies)
        sets.push_back(v.key + "=" + value_text(sweep::draw(v, s)));
      scenario::Scenario sc;
      try {
        sc = file_.load(sets);
      } catch (const scenario::ScenarioError& e) {
        report::ControllerResult r;
        r.status.reason = sim::StopReason::kInvalidDraw;
        const std::string text = e.what();
        r.status.message = text.substr(0, text.find('\n'));
        return sweep::RunResults{r};
      }
      std::erase_if(sc.controllers, [&](const auto& c) { return c.name != spec_.controller; });
      // Draw j's noise is run j's of adrcsm sweep with the same --seed and --samples; without
      // draws, the scenario's own.
      if (opt_.samples > 0)
        sc.simulation.seed =
            sim::run_noise_seed(sc.simulation.seed, opt_.seed, static_cast<std::uint64_t>(j));
      return run::simulate_scenario(sc, nullptr, 1, true);
    });
    TuneEvaluation e;
    const std::size_t m = spec_.constraints.size(), names = spec_.names.size();
    std::vector<double> f(results.size());
    std::vector<std::vector<double>> g(m, std::vector<double>(results.size()));
    std::vector<std::vector<double>> metric(names, std::vector<double>(results.size()));
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t j = 0; j < results.size(); ++j) {
      const report::ControllerResult& r = results[j].front();
      std::string why;
      std::vector<double> values_j(names, kNaN);
      if (!r.status.ok()) {
        why = fmt::format("draw {}: {}", j, r.status.message);
      } else {
        // formula_names order: metric by metric, channel by channel within one.
        std::size_t i = 0;
        for (const auto& c : sim::kMetricColumns)
          for (const auto& ch : r.channels) values_j[i++] = ch.metrics.*(c.member);
      }
      f[j] = why.empty() ? (*spec_.objective)(values_j) : kNaN;
      for (std::size_t i = 0; i < m; ++i)
        g[i][j] = why.empty() ? spec_.constraints[i].g(values_j) : kNaN;
      if (why.empty() && !std::isfinite(f[j]))
        why = fmt::format("draw {}: the objective is undefined ({})", j,
                          undefined_names(spec_.objective->used(), values_j));
      for (std::size_t i = 0; i < m && why.empty(); ++i)
        if (!std::isfinite(g[i][j]))
          why =
              fmt::format("draw {}: constraint \"{}\" is undefined ({})", j,
                          spec_.constraints[i].text, undefined_names(constraint_used(i), values_j));
      if (!why.empty()) {
        if (e.failed++ == 0) e.failure = why;
        f[j] = kNaN;
      }
      for (std::size_t i = 0; i < names; ++i) metric[i][j] = values_j[i];
    }
    e.objective = reduce(f, spec_.statistic);
    for (auto& gi : g) e.g.push_back(reduce(gi, spec_.statistic));
    for (auto& mi : metric) e.metrics.push_back(reduce(mi, spec_.statistic));
    return e;
  }

 private:
  // The used names whose value is not finite, "settling_time = nan".
  std::string undefined_names(const std::vector<std::string>& used,
                              const std::vector<double>& values) const {
    std::string out;
    for (const auto& n : used) {
      const auto at = std::find(spec_.names.begin(), spec_.names.end(), n) - spec_.names.begin();
      if (!std::isfinite(values[at]))
        out += (out.empty() ? "" : ", ") + n + " = " + value_text(values[at]);
    }
    return out.empty() ? "it is not finite" : out;
  }
  std::vector<std::string> constraint_used(std::size_t i) const {
    std::vector<std::string> u = spec_.constraints[i].lhs.used();
    for (const auto& n : spec_.constraints[i].rhs.used()) u.push_back(n);
    return u;
  }

  const scenario::ScenarioFile& file_;
  const TuneOptions& opt_;
  const TuneSpec& spec_;
};

// The evaluations of a search, at most `budget`; a point asked for again is not run again.
class Search {
 public:
  Search(const Evaluator& evaluator, const TuneSpec& spec, long budget, TuneProgress& progress)
      : evaluator_(evaluator), spec_(spec), budget_(budget), progress_(progress) {}

  void add(TuneEvaluation e, std::vector<double> unit) {
    if (e.in_box && e.feasible() && (!best_ || e.objective < *best_)) best_ = e.objective;
    if (std::isfinite(e.objective)) {
      worst_ = std::max(worst_, e.objective);
      least_ = std::min(least_, e.objective);
    }
    for (std::size_t i = 0; i < e.g.size(); ++i)
      if (std::isfinite(e.g[i])) g_scale_[i] = std::max(g_scale_[i], std::abs(e.g[i]));
    cache_[cell(unit)] = history_.size();
    units_.push_back(std::move(unit));
    history_.push_back(std::move(e));
    progress_.show(static_cast<long>(history_.size()), best_);
  }

  // One NLopt stage of at most `evaluations` new evaluations from `start`: the global one
  // (DIRECT-L on merit()), or the local one (BOBYQA, or COBYLA on the constraints).
  void stage(bool global, long evaluations, std::vector<double> start) {
    const std::size_t n = spec_.keys.size();
    const bool constrained = !spec_.constraints.empty();
    nlopt::opt o(global        ? nlopt::GN_DIRECT_L
                 : constrained ? nlopt::LN_COBYLA
                               : nlopt::LN_BOBYQA,
                 static_cast<unsigned>(n));
    o.set_lower_bounds(std::vector<double>(n, 0.0));
    o.set_upper_bounds(std::vector<double>(n, 1.0));
    o.set_maxeval(static_cast<int>(evaluations) + 1);
    if (!global) {
      o.set_initial_step(std::vector<double>(n, 0.1));
      o.set_xtol_abs(std::vector<double>(n, 1e-9));
    }
    stage_ = global ? "global" : "local";
    global_ = global;
    limit_ = std::min(budget_, static_cast<long>(history_.size()) + evaluations);
    o.set_min_objective(&Search::objective_of, this);
    std::vector<std::pair<Search*, std::size_t>> data;
    data.reserve(spec_.constraints.size());
    for (std::size_t i = 0; i < spec_.constraints.size() && !global; ++i)
      data.emplace_back(this, i);
    for (auto& d : data) o.add_inequality_constraint(&Search::constraint_of, &d, 0.0);
    double f = 0;
    try {
      o.optimize(start, f);
    } catch (const nlopt::forced_stop&) {
    } catch (const nlopt::roundoff_limited&) {
    } catch (const std::runtime_error&) {
      if (!error_) throw;
    }
    if (error_) std::rethrow_exception(error_);
  }

  const std::vector<TuneEvaluation>& history() const { return history_; }
  const std::vector<std::vector<double>>& units() const { return units_; }
  long left() const { return budget_ - static_cast<long>(history_.size()); }

 private:
  // The cache's key of a unit point: its coordinates to 1e-12 of the box, so that a point
  // that differs from one evaluated in the last bits only (the scenario's a = 0.5 and
  // DIRECT's centre 0.49999999999999994 of [0.05, 0.95]) is not simulated again.
  static std::vector<long long> cell(const std::vector<double>& u) {
    std::vector<long long> c(u.size());
    for (std::size_t k = 0; k < u.size(); ++k) c[k] = std::llround(u[k] * 1e12);
    return c;
  }
  // The evaluation at unit point u: from the cache, or run (counting against the stage).
  const TuneEvaluation& at(const std::vector<double>& u) {
    if (const auto it = cache_.find(cell(u)); it != cache_.end()) return history_[it->second];
    if (static_cast<long>(history_.size()) >= limit_) throw nlopt::forced_stop();
    std::vector<double> values(u.size());
    for (std::size_t k = 0; k < u.size(); ++k) values[k] = spec_.keys[k].value_at(u[k]);
    TuneEvaluation e = evaluator_.evaluate(values);
    e.stage = stage_;
    e.values = values;
    add(std::move(e), u);
    return history_.back();
  }
  // The value the local models see for a failed evaluation: finite and worse than any seen.
  double failed_objective() const {
    if (!std::isfinite(worst_)) return 1.0;
    return worst_ + (worst_ - least_) + std::abs(worst_) + 1e-300;
  }
  // What DIRECT-L minimises. Without constraints the objective (a failed point as
  // failed_objective()). With them, feasible points before infeasible ones, whatever their
  // objective: 0.5 + atan(f / s) / pi in (0, 1) for a feasible point, 1 + V for one that
  // violates, V = sum of max(0, g_i) / S_i, so that DIRECT-L descends the violation until it
  // finds the feasible set, then the objective within it. V is mapped to V / (1 + V), so
  // that a failed point, 2, ranks after every violating one, whenever either was seen. s and
  // S_i are evaluation 0's |f| and |g_i| (1 where 0 or undefined).
  double merit(const TuneEvaluation& e) const {
    if (spec_.constraints.empty())
      return std::isfinite(e.objective) ? e.objective : failed_objective();
    const TuneEvaluation& first = history_.front();
    auto scale = [](double v) { return std::isfinite(v) && v != 0 ? std::abs(v) : 1.0; };
    bool failed = !std::isfinite(e.objective);
    double v = 0;
    for (std::size_t i = 0; i < e.g.size(); ++i) {
      failed = failed || !std::isfinite(e.g[i]);
      if (e.g[i] > 0) v += e.g[i] / scale(first.g[i]);
    }
    if (failed) return 2.0;
    if (v > 0) return 1.0 + v / (1.0 + v);
    return 0.5 + std::atan(e.objective / scale(first.objective)) / std::numbers::pi;
  }
  static double objective_of(const std::vector<double>& u, std::vector<double>&, void* data) {
    auto* self = static_cast<Search*>(data);
    return self->guarded([&] {
      const TuneEvaluation& e = self->at(u);
      if (self->global_) return self->merit(e);
      return std::isfinite(e.objective) ? e.objective : self->failed_objective();
    });
  }
  static double constraint_of(const std::vector<double>& u, std::vector<double>&, void* data) {
    auto* d = static_cast<std::pair<Search*, std::size_t>*>(data);
    Search* self = d->first;
    return self->guarded([&] {
      const double g = self->at(u).g[d->second];
      if (std::isfinite(g)) return g;
      return 1.0 + 2.0 * self->g_scale_[d->second];
    });
  }
  // NLopt turns an exception of the callback into "nlopt failure": keep ours to rethrow.
  template <class F>
  double guarded(F&& f) {
    try {
      return f();
    } catch (const nlopt::forced_stop&) {
      throw;
    } catch (...) {
      if (!error_) error_ = std::current_exception();
      throw nlopt::forced_stop();
    }
  }

  const Evaluator& evaluator_;
  const TuneSpec& spec_;
  long budget_;
  TuneProgress& progress_;
  std::vector<TuneEvaluation> history_;
  std::vector<std::vector<double>> units_;
  std::map<std::vector<long long>, std::size_t> cache_;
  std::optional<double> best_;
  double worst_ = -HUGE_VAL, least_ = HUGE_VAL;
  std::map<std::size_t, double> g_scale_;
  const char* stage_ = "";
  bool global_ = false;
  long limit_ = 0;
  std::exception_ptr error_;
};

}  // namespace

run::Outcome run(const TuneOptions& opt, TuneResult* result) {
  auto fail = [&](const std::string& text) {
    return run::Outcome::bad_input(scenario::one_line(text));
  };
  if (sweep::mpi_size() > 1) return fail("runs on one process; use --jobs for threads");
  TuneSpec spec;
  std::optional<scenario::ScenarioFile> file;
  scenario::Scenario nominal;
  try {
    file.emplace(opt.scenario);
    nominal = file->load(opt.sets);
  } catch (const scenario::ScenarioError& e) {
    return fail(e.what());
  }
  if (nominal.reaching) {
    return fail(opt.scenario.string() + " is a [reaching] scenario; tune runs closed loops");
  }
  if (const std::string problem = make_spec(opt, *file, nominal, spec); !problem.empty())
    return fail(problem);

  const Evaluator evaluator(*file, opt, spec);
  TuneProgress progress(opt.budget, opt.quiet);
  Search search(evaluator, spec, opt.budget, progress);
  // Evaluation 0: the scenario as given, with the values it has for the free keys.
  {
    TuneEvaluation e = evaluator.evaluate(std::nullopt);
    e.stage = "scenario";
    e.values = spec.start;
    std::vector<double> unit(spec.keys.size());
    for (std::size_t k = 0; k < spec.keys.size(); ++k) {
      const double v = spec.start[k];
      e.in_box = e.in_box && std::isfinite(v) && v >= spec.keys[k].lo && v <= spec.keys[k].hi;
      unit[k] = std::isfinite(v) ? spec.keys[k].unit_of(v) : -1.0;  // -1: never asked for
    }
    if (!e.in_box) std::fill(unit.begin(), unit.end(), -1.0);
    search.add(std::move(e), unit);
  }
  const StagePlan plan = stage_plan(opt.budget, spec.keys.size());
  search.stage(true, plan.global, std::vector<double>(spec.keys.size(), 0.5));
  if (plan.local > 0 && search.left() > 0) {
    const std::size_t from = pick_best(search.history()).value_or(closest(search.history()));
    std::vector<double> start = search.units()[from];
    if (std::any_of(start.begin(), start.end(), [](double u) { return u < 0; }))
      start.assign(spec.keys.size(), 0.5);
    search.stage(false, search.left(), start);
  }
  progress.end();

  TuneResult found;
  found.history = search.history();
  found.best = pick_best(found.history);
  found.closest = closest(found.history);
  for (const auto& k : spec.keys) found.keys.push_back(k.key);
  found.metric_names = spec.names;
  run::Outcome out = write_tune_outputs(opt, spec, *file, found);
  if (result) *result = std::move(found);
  return out;
}

}  // namespace adrcsm::tune
