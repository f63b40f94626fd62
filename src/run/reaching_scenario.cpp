// adrcsm run: a [reaching] scenario: s(t) of every law from one s0 on a common grid, the
// reaching times (reaching.cpp) and their summary.
#include <fmt/format.h>

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "report/figures.hpp"
#include "report/output_dir.hpp"
#include "run.hpp"
#include "runner_parts.hpp"

namespace adrcsm::run {

namespace {

// Every loop ends: s(t) of a law on the grid takes at most this many integration steps.
constexpr long kMaxTraceSteps = 10000000;

// s(t) of one law on the scenario's grid, from the dense output, held at 0 once reached.
std::vector<double> reaching_column(const scenario::ReachingSpec& spec,
                                    const scenario::NamedLaw& nl, long n,
                                    const std::optional<double>& reached_at) {
  namespace odeint = boost::numeric::odeint;
  using State = std::array<double, 1>;
  const auto f = sim::law_function(nl.law);
  auto system = [&](const State& x, State& dx, double) { dx[0] = f(x[0]); };
  auto stepper = odeint::make_dense_output(1e-10, 1e-10, odeint::runge_kutta_dopri5<State>());
  State x{spec.s0};
  stepper.initialize(x, 0.0, 1e-6);
  std::vector<double> col(n);
  if (n > 0) col[0] = spec.s0;
  long steps = 0;
  for (long k = 1; k < n; ++k) {
    const double t = static_cast<double>(k) * spec.sample_time;
    if (reached_at && t >= *reached_at) {
      col[k] = 0.0;
      continue;
    }
    while (stepper.current_time() < t) {
      if (++steps > kMaxTraceSteps)
        throw std::runtime_error(
            "[reaching] law " + nl.name + ": s(t) from s0 = " + fmt::format("{}", spec.s0) +
            " took more than " + std::to_string(kMaxTraceSteps) + " integration steps");
      stepper.do_step(system);
    }
    State v;
    stepper.calc_state(t, v);
    col[k] = v[0];
  }
  return col;
}

void write_reaching_csv(const std::filesystem::path& file, const scenario::ReachingSpec& spec,
                        const std::vector<std::vector<double>>& columns, long n) {
  report::OutputFile csv(file);
  auto& o = csv.stream();
  o << "t";
  for (const auto& nl : spec.laws) o << ',' << nl.name;
  o << '\n';
  for (long k = 0; k < n; ++k) {
    o << fmt::format("{}", static_cast<double>(k) * spec.sample_time);
    for (const auto& col : columns) o << fmt::format(",{}", col[k]);
    o << '\n';
  }
  csv.commit();
}

// Theorem 1's C belongs to BRL: written where a BRL is among the laws.
bool has_brl(const RunOutcome& out) {
  return std::any_of(out.reaching.begin(), out.reaching.end(),
                     [](const ReachingRow& r) { return r.type == "brl"; });
}

void write_reaching_json(const std::filesystem::path& file, const scenario::Scenario& sc,
                         const RunOutcome& out) {
  nlohmann::json root;
  root["scenario"] = sc.name;
  root["s0"] = sc.reaching->s0;
  if (has_brl(out)) root["brl_constant"] = brl_constant();
  for (const auto& r : out.reaching) {
    nlohmann::json j{{"name", r.name}, {"type", r.type}};
    j["analytic"] = r.kind == ReachKind::kFinite ? nlohmann::json(r.analytic) : nullptr;
    j["asymptotic"] = r.kind == ReachKind::kAsymptotic;
    j["numeric"] = r.numeric ? nlohmann::json(*r.numeric) : nullptr;
    if (r.rounded_to_zero) j["numeric_rounded_to_zero"] = *r.rounded_to_zero;
    root["laws"].push_back(j);
  }
  report::OutputFile f(file);
  f.stream() << root.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  f.commit();
}

void write_reaching_summary(const std::filesystem::path& file, const scenario::Scenario& sc,
                            const RunOutcome& out) {
  report::OutputFile f(file);
  auto& o = f.stream();
  o << "# " << sc.name << "\n\n";
  if (!sc.description.empty()) o << sc.description << "\n\n";
  o << "| law | type | closed form [s] | numeric (Odeint dopri5) [s] |\n|---|---|---|---|\n";
  for (const auto& r : out.reaching) {
    const std::string a = closed_form_text(r);
    o << "| " << r.name << " | " << r.type << " | " << a << " | " << numeric_text(r) << " |\n";
  }
  if (has_brl(out)) o << fmt::format("\nTheorem 1 constant C = {:.10f}\n", brl_constant());
  f.commit();
}

}  // namespace

RunOutcome detail::run_reaching(const scenario::Scenario& sc, const RunOptions& opt) {
  const auto& spec = *sc.reaching;
  RunOutcome out;
  const long n = std::lround(spec.duration / spec.sample_time) + 1;
  std::vector<std::vector<double>> columns;
  for (const auto& nl : spec.laws) {
    out.reaching.push_back(reaching_row(nl.name, nl.law, spec.s0, spec.duration));
    columns.push_back(reaching_column(spec, nl, n, out.reaching.back().numeric));
  }
  write_reaching_csv(opt.out_dir / "reaching.csv", spec, columns, n);
  write_reaching_json(opt.out_dir / "metrics.json", sc, out);
  write_reaching_summary(opt.out_dir / "summary.md", sc, out);
  if (opt.figures) {
    report::LinePlot plot;
    plot.name = sc.name + "-s";
    plot.title = "Reaching laws from s0 = " + fmt::format("{}", spec.s0);
    plot.x_label = "t [" + sc.plot.time_unit + "]";
    plot.y_label = "s";
    for (const auto& nl : spec.laws)
      plot.series.push_back({nl.name, opt.out_dir / "reaching.csv", "t", nl.name});
    add_figures(sc, report::draw(opt.out_dir, plot), out);
  }
  return out;
}

}  // namespace adrcsm::run
