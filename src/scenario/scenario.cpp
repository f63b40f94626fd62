#include "scenario.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "factories.hpp"
#include "overrides.hpp"
#include "reader.hpp"

namespace adrcsm::scenario {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// --- Laws and observers --------------------------------------------------------------------

sim::LawConfig read_law(Reader& r) { return read_one_of<sim::LawConfig>(r, AllLaws<double>{}); }

sim::ObserverConfig read_observer(Reader& r) {
  return read_one_of<sim::ObserverConfig>(r, AllObservers<double>{});
}

// A name used in file names: starts with a letter or digit; then letters, digits, '_',
// '-' and, unless it names a controller (whose name is a segment of --set keys), '.'.
bool valid_name(const std::string& s, bool allow_dot = true) {
  return !s.empty() && std::isalnum(static_cast<unsigned char>(s[0])) &&
         std::all_of(s.begin(), s.end(), [&](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
                  (allow_dot && c == '.');
         });
}

// --- Sections ------------------------------------------------------------------------------

// b and x0 of a two-state plant.
template <class P>
void read_two_state(Reader& r, P& p) {
  p.b = r.number("b", 1.0, Domain::kNonZero);
  if (r.has("x0")) {
    const auto x0 = r.numbers("x0", 2, Domain::kFinite);
    p.x0 = {x0[0], x0[1]};
  }
}

void read_expression_plant(Reader& r, sim::ExpressionPlantParams& p) {
  read_two_state(r, p);
  auto& e = p.expression;
  e.g = r.string("g", "0");
  e.h = r.string("h", std::nullopt);
  e.g_dot = r.string("g_dot", "");
  if (const toml::table* params = r.table("parameters", false)) {
    Reader pr(*params, r.full("parameters"), r.file());
    for (auto&& [k, v] : *params) {
      const std::string name(k.str());
      if (const std::string problem = sim::parameter_name_problem(name); !problem.empty())
        pr.fail(&v, name,
                "not a usable parameter name (" + problem +
                    "); allowed: " + sim::parameter_name_form());
      e.parameters[name] = pr.number(name, std::nullopt, Domain::kFinite);
    }
  }
  try {
    sim::ExpressionPlant check(e, p.b, p.x0);
  } catch (const sim::ExpressionError& err) {
    r.fail(r.raw().get(err.which), err.which, err.what());
  }
}

template <sim::PaperPlantKind kKind>
PlantSpec read_paper_plant(Reader& r) {
  sim::PaperPlantParams p;
  p.kind = kKind;
  read_two_state(r, p);
  return p;
}

PlantSpec read_expression(Reader& r) {
  sim::ExpressionPlantParams p;
  read_expression_plant(r, p);
  return p;
}

PlantSpec read_joint_pair(Reader& r) {
  sim::JointPairParams p;
  read_fields(r, p);
  if (const ParamError e = p.validate()) {  // the cross-field check on the inertias
    const toml::node* n = r.raw().get(e.name);
    r.fail(n, e.name, number_text(e.value) + " is outside the allowed range " + e.allowed);
  }
  return p;
}

// Every [plant] model key and its reader, in one table: the allowed keys are the table's.
struct PlantModel {
  const char* key;
  PlantSpec (*read)(Reader&);
};
constexpr PlantModel kPlantModels[] = {
    {"paper-nominal", read_paper_plant<sim::PaperPlantKind::kNominal>},
    {"paper-matched", read_paper_plant<sim::PaperPlantKind::kMatched>},
    {"paper-unmatched", read_paper_plant<sim::PaperPlantKind::kUnmatched>},
    {"expression", read_expression},
    {Describe<sim::JointPairParams>::kKey, read_joint_pair},
};

PlantSpec read_plant(Reader& r) {
  std::vector<std::string> models;
  for (const auto& m : kPlantModels) models.emplace_back(m.key);
  const std::string model = r.string("model", std::nullopt, models);
  PlantSpec out;
  for (const auto& m : kPlantModels)
    if (model == m.key) out = m.read(r);
  r.done();
  return out;
}

ReferenceSpec read_reference(Reader& r) {
  return read_one_of<ReferenceSpec>(
      r, sim::AllReferences{}, "signal", []<class P>(Reader& rr, P& p) {
        if constexpr (std::is_same_v<P, sim::ExpressionReferenceParams>) {
          p.xd = rr.string("xd", std::nullopt);
          p.xd_dot = rr.string("xd_dot", "");
          p.xd_ddot = rr.string("xd_ddot", "");
          try {
            sim::ExpressionReference check(p);
          } catch (const sim::ExpressionError& e) {
            rr.fail(rr.raw().get(e.which), e.which, e.what());
          }
        }
      });
}

ControllerSpec read_controller(Reader& r, int channels) {
  ControllerSpec c;
  c.name = r.string("name", std::nullopt);
  if (!valid_name(c.name, false))
    r.fail(r.raw().get("name"), "name",
           "\"" + c.name +
               "\" is not allowed; start with a letter or digit, then use letters, "
               "digits, '_' or '-'");
  c.params.c1 = r.number("c1", std::nullopt, Domain::kPositive);
  if (const toml::node* n = r.raw().get("b0"); n && n->is_array()) {
    if (channels == 1) r.fail(n, "b0", "expected a number (the plant has one channel)");
    c.b0_per_channel = r.numbers("b0", static_cast<std::size_t>(channels), Domain::kNonZero);
    c.params.b0 = c.b0_per_channel[0];
  } else {
    c.b0_from_plant = channels > 1 && !r.has("b0");
    c.params.b0 = r.number("b0", 1.0, Domain::kNonZero);
  }
  c.params.u_max = r.number("u_max", kInf, Domain::kPositiveOrInf);
  {
    const toml::table* law = r.table("law", true);
    Reader lr(*law, r.full("law"), r.file());
    c.law = read_law(lr);
  }
  if (const toml::table* obs = r.table("observer", false)) {
    Reader orr(*obs, r.full("observer"), r.file());
    c.observer = read_observer(orr);
  } else {
    c.observer = NoObserverParams{};
  }
  r.done();
  return c;
}

void read_reaching(Reader& r, Scenario& sc) {
  ReachingSpec spec;
  spec.s0 = r.number("s0", std::nullopt, Domain::kFinite);
  spec.duration = r.number("duration", std::nullopt, Domain::kPositive);
  spec.sample_time = r.number("sample_time", 1e-3, Domain::kPositive);
  if (const double samples = spec.duration / spec.sample_time; samples > kMaxReachingSamples)
    r.fail(r.raw().get("sample_time"), "sample_time",
           "duration / sample_time = " + number_text(samples) + " samples exceeds the limit " +
               number_text(kMaxReachingSamples) + " of a [reaching] scenario");
  const toml::node* laws = r.find("laws");
  const toml::array* arr = laws ? laws->as_array() : nullptr;
  if (!arr || arr->empty())
    r.fail(laws, "laws", "expected a non-empty array of tables {name = ..., type = ..., ...}");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::table* t = (*arr)[i].as_table();
    const std::string key = "laws[" + std::to_string(i) + "]";
    if (!t) r.fail(&(*arr)[i], key, "expected a table {name = ..., type = ..., ...}");
    Reader lr(*t, r.full(key), r.file());
    NamedLaw nl;
    nl.name = lr.string("name", std::nullopt);
    if (!valid_name(nl.name))
      lr.fail(t->get("name"), "name",
              "start with a letter or digit, then use letters, digits, '_', '-' or '.'");
    // read_law calls done(); "name" is then among the used keys.
    nl.law = read_law(lr);
    spec.laws.push_back(std::move(nl));
  }
  r.done();
  sc.reaching = std::move(spec);
}

void read_paper(Reader& r, Scenario& sc) {
  for (auto&& [k, v] : r.raw()) {
    const std::string key(k.str());
    if (key == "source") {
      sc.paper_source = r.string("source", "");
      continue;
    }
    if (key == "error_unit") {
      sc.paper_error_unit = r.string("error_unit", "rad", {"rad", "deg"});
      continue;
    }
    r.find(key);
    const toml::table* t = v.as_table();
    if (!t) r.fail(&v, key, "expected a table of the paper's metric values for controller " + key);
    for (auto&& [mk, mv] : *t) {
      const auto num = mv.value<double>();
      if (!mv.is_number() || !num)
        r.fail(&mv, key + "." + std::string(mk.str()), "expected a number");
      sc.paper_values[key][std::string(mk.str())] = *num;
    }
  }
}

// Validates one parsed file with the overrides applied to its (own copy of the) table.
Scenario from_table(toml::table root, const std::filesystem::path& file,
                    const std::vector<std::string>& overrides) {
  const std::string path = file.string();
  for (const auto& o : overrides) apply_override(root, o);

  Scenario sc;
  sc.file = file;
  Reader r(root, "", path);
  sc.name = r.string("name", std::nullopt);
  if (!valid_name(sc.name))
    r.fail(root.get("name"), "name",
           "start with a letter or digit, then use letters, digits, '_', '-' or '.'");
  sc.description = r.string("description", "");
  if (const toml::table* paper = r.table("paper", false)) {
    Reader pr(*paper, "paper", path);
    read_paper(pr, sc);
  }

  if (const toml::table* reaching = r.table("reaching", false)) {
    Reader rr(*reaching, "reaching", path);
    read_reaching(rr, sc);
    r.done();
    return sc;
  }

  {
    Reader sr(*r.table("simulation", true), "simulation", path);
    auto& s = sc.simulation;
    s.duration = sr.number("duration", std::nullopt, Domain::kPositive);
    s.sample_time = sr.number("sample_time", std::nullopt, Domain::kPositive);
    s.substeps = sr.integer("substeps", 1, 1, 10000);
    s.mode = sr.string("mode", "sampled", {"sampled", "continuous"}) == "sampled"
                 ? sim::Mode::kSampled
                 : sim::Mode::kContinuous;
    s.state_bound = sr.number("state_bound", 1e8, Domain::kPositive);
    const double samples = s.duration / s.sample_time;
    if (samples > kMaxSamples)
      sr.fail(sr.raw().get("sample_time"), "sample_time",
              "duration / sample_time = " + number_text(samples) + " samples exceeds the limit " +
                  number_text(kMaxSamples));
    if (std::lround(samples) < 1)
      sr.fail(sr.raw().get("duration"), "duration", "shorter than one sample_time");
    sr.done();
  }
  {
    Reader pr(*r.table("plant", true), "plant", path);
    sc.plant = read_plant(pr);
  }
  const auto plant = make_plant(sc.plant);
  const int channels = plant->channels();
  // A stiff plant (the joint pair's smoothed friction) has a largest stable RK4 step.
  if (const double step = sc.simulation.sample_time / sc.simulation.substeps,
      limit = plant->max_stable_step();
      step > limit) {
    const toml::table& sim_table = *root.get_as<toml::table>("simulation");
    const toml::node* n = sim_table.get("substeps");
    Reader(sim_table, "simulation", path)
        .fail(n ? n : sim_table.get("sample_time"), n ? "substeps" : "sample_time",
              "the RK4 step sample_time / substeps = " + number_text(step) +
                  " s exceeds the plant's stable step " + number_text(limit) +
                  " s; use substeps >= " +
                  std::to_string(static_cast<long>(std::ceil(sc.simulation.sample_time / limit))));
  }
  {
    Reader rr(*r.table("reference", true), "reference", path);
    sc.reference = read_reference(rr);
  }
  {
    const toml::node* n = r.find("controller");
    const toml::array* arr = n ? n->as_array() : nullptr;
    if (!arr || arr->empty()) r.fail(n, "controller", "expected one or more [[controller]] tables");
    std::set<std::string> names;
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const std::string key = "controller[" + std::to_string(i) + "]";
      const toml::table* t = (*arr)[i].as_table();
      if (!t) r.fail(&(*arr)[i], key, "expected a table");
      Reader cr(*t, key, path);
      ControllerSpec c = read_controller(cr, channels);
      if (!names.insert(c.name).second)
        cr.fail(t->get("name"), "name", "\"" + c.name + "\" is used by another controller");
      if (std::holds_alternative<ModelObserverParams>(c.observer) && !plant->knows_e3())
        cr.fail(t->get("observer"), "observer",
                "\"model\" needs the plant's g' (set plant.g_dot) when g is not constant");
      sc.controllers.push_back(std::move(c));
    }
  }
  // Default steady window: the last 2 s, or the whole run when it is shorter.
  sc.metrics.steady_window = std::min(2.0, sc.simulation.duration);
  if (const toml::table* m = r.table("metrics", false)) {
    Reader mr(*m, "metrics", path);
    auto& mc = sc.metrics;
    mc.steady_window = mr.number("steady_window", mc.steady_window, Domain::kPositive);
    mc.reaching_tolerance = mr.number("reaching_tolerance", 1e-2, Domain::kPositive);
    if (mr.has("window")) {
      const auto w = mr.numbers("window", 2, Domain::kNonNegative);
      if (!(w[1] > w[0]))
        mr.fail(m->get("window"), "window", "expected [start, end] with end > start");
      mc.window_start = w[0];
      mc.window_end = w[1];
      const double last =
          static_cast<double>(sim::sample_count(sc.simulation) - 1) * sc.simulation.sample_time;
      if (w[0] > last)
        mr.fail(m->get("window"), "window",
                "starts at " + number_text(w[0]) + " s, after the last sample at " +
                    number_text(last) + " s: no sample would be measured");
      if (mc.steady_window > std::min(w[1], sc.simulation.duration) - w[0])
        mr.fail(m->get("steady_window"), "steady_window",
                number_text(mc.steady_window) + " is longer than the metrics window [" +
                    number_text(w[0]) + ", " + number_text(std::min(w[1], sc.simulation.duration)) +
                    "]");
    }
    if (mc.steady_window > sc.simulation.duration)
      mr.fail(m->get("steady_window"), "steady_window",
              number_text(mc.steady_window) +
                  " is longer than simulation.duration = " + number_text(sc.simulation.duration));
    mr.done();
  }
  r.done();
  return sc;
}

}  // namespace

Scenario load(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  return from_table(parse(file.string()), file, overrides);
}

std::vector<Scenario> load_variants(const std::filesystem::path& file,
                                    const std::vector<std::vector<std::string>>& override_sets,
                                    std::size_t* failed) {
  const toml::table root = parse(file.string());
  std::vector<Scenario> out;
  out.reserve(override_sets.size());
  for (const auto& overrides : override_sets) {
    if (failed) *failed = out.size();
    out.push_back(from_table(root, file, overrides));
  }
  return out;
}

}  // namespace adrcsm::scenario
