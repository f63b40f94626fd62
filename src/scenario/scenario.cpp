#include "scenario.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "factories.hpp"
#include "overrides.hpp"
#include "reader.hpp"
#include "report_keys.hpp"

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
  r.attempt([&] { p.b = r.number("b", 1.0, Domain::kNonZero); });
  r.attempt([&] {
    if (r.find("x0")) {  // find(): x0 is a key of the plant even where absent
      const auto x0 = r.numbers("x0", 2, Domain::kFinite);
      p.x0 = {x0[0], x0[1]};
    }
  });
}

// [plant.parameters], of any model: name = number. A bad entry is an error of its own and is
// left out.
sim::Parameters read_parameters(Reader& r) {
  sim::Parameters out;
  const toml::table* params = r.table("parameters", false);
  if (!params) return out;
  Reader pr = r.sub(*params, "parameters");
  for (auto&& [k, v] : *params) {
    const std::string name(k.str());
    const toml::node* node = &v;
    pr.attempt([&] {
      if (const std::string problem = sim::parameter_name_problem(name); !problem.empty())
        pr.fail(node, name,
                "not a usable parameter name (" + problem +
                    "); allowed: " + sim::parameter_name_form());
      out[name] = pr.number(name, std::nullopt, Domain::kFinite);
    });
  }
  return out;
}

void read_expression_plant(Reader& r, sim::ExpressionPlantParams& p, const sim::Parameters& params,
                           std::set<std::string>& used) {
  const std::size_t before = r.errors();
  read_two_state(r, p);
  auto& e = p.expression;
  e.parameters = params;
  r.attempt([&] { e.g = r.string("g", "0"); });
  r.attempt([&] { e.h = r.string("h", std::nullopt); });
  r.attempt([&] { e.g_dot = r.string("g_dot", ""); });
  // The expressions are compiled only when what they use was read.
  r.give_up_if_failed(before);
  try {
    sim::ExpressionPlant check(e, p.b, p.x0);
    const auto in_g_h = check.used_parameters();
    used.insert(in_g_h.begin(), in_g_h.end());
  } catch (const sim::ExpressionError& err) {
    r.fail(r.raw().get(err.which), err.which, err.what());
  }
}

template <sim::PaperPlantKind kKind>
PlantSpec read_paper_plant(Reader& r, const sim::Parameters&, std::set<std::string>&) {
  sim::PaperPlantParams p;
  p.kind = kKind;
  read_two_state(r, p);
  return p;
}

PlantSpec read_expression(Reader& r, const sim::Parameters& params, std::set<std::string>& used) {
  sim::ExpressionPlantParams p;
  read_expression_plant(r, p, params, used);
  return p;
}

PlantSpec read_joint_pair(Reader& r, const sim::Parameters&, std::set<std::string>&) {
  sim::JointPairParams p;
  const std::size_t before = r.errors();
  // The joint pair's own encoder and noise keys became the layer every plant has.
  constexpr std::pair<const char*, const char*> kMoved[] = {
      {"encoder_counts_4", "[sensor.y] counts_per_rev"},
      {"encoder_counts_5", "[sensor.y] counts_per_rev"},
      {"noise_position_4", "[sensor.y] noise"},
      {"noise_position_5", "[sensor.y] noise"},
      {"noise_velocity_4", "[sensor.y_dot] noise"},
      {"noise_velocity_5", "[sensor.y_dot] noise"},
      {"seed", "[simulation] seed"}};
  for (const auto& moved : kMoved) {
    const char *old_key = moved.first, *new_key = moved.second;  // (clang 14 captures no binding)
    if (r.has(old_key))  // find() only then: an absent one is no key to suggest
      if (const toml::node* n = r.find(old_key))
        r.attempt([&] {
          r.fail(n, old_key,
                 std::string("moved to the sensor layer, the same for every plant and both joints: "
                             "give ") +
                     new_key + " (docs/scenarios.md, [sensor])");
        });
  }
  read_fields(r, p);
  r.give_up_if_failed(before);
  if (const ParamError e = p.validate()) {  // the cross-field check on the inertias
    const toml::node* n = r.raw().get(e.name);
    r.fail(n, e.name, number_text(e.value) + " is outside the allowed range " + e.allowed);
  }
  return p;
}

// Every [plant] model key and its reader, in one table: the allowed keys are the table's.
// Each reader gets the [plant.parameters] (its numbers are read as expressions in them
// already) and adds the parameters its own expressions use.
struct PlantModel {
  const char* key;
  PlantSpec (*read)(Reader&, const sim::Parameters&, std::set<std::string>&);
};
constexpr PlantModel kPlantModels[] = {
    {"paper-nominal", read_paper_plant<sim::PaperPlantKind::kNominal>},
    {"paper-matched", read_paper_plant<sim::PaperPlantKind::kMatched>},
    {"paper-unmatched", read_paper_plant<sim::PaperPlantKind::kUnmatched>},
    {"expression", read_expression},
    {Describe<sim::JointPairParams>::kKey, read_joint_pair},
};

// The [plant] table into sc.plant and sc.plant_parameters; the parameters that its
// expressions use are added to `used`.
void read_plant(Reader& r, Scenario& sc, std::set<std::string>& used) {
  std::vector<std::string> models;
  for (const auto& m : kPlantModels) models.emplace_back(m.key);
  const std::string model = r.string("model", std::nullopt, models);
  const std::size_t before = r.errors();
  r.attempt([&] { sc.plant_parameters = read_parameters(r); });
  r.accept_expressions(sc.plant_parameters, used);
  for (const auto& m : kPlantModels)
    if (model == m.key) r.attempt([&] { sc.plant = m.read(r, sc.plant_parameters, used); });
  r.done();
  r.give_up_if_failed(before);
}

// A [plant.parameters] entry that no expression uses would take any value, a draw or a --set,
// and change nothing: an error at its line.
void check_parameters_used(Reader& plant_reader, const Scenario& sc,
                           const std::set<std::string>& used) {
  const toml::table* params = plant_reader.raw().get_as<toml::table>("parameters");
  if (!params) return;
  Reader pr = plant_reader.sub(*params, "parameters");
  for (const auto& entry : sc.plant_parameters)
    if (const std::string& name = entry.first; !used.count(name))
      pr.attempt([&] {
        pr.fail(params->get(name), name,
                "not used by any expression of the plant (used: " + sim::name_list(used) + ")");
      });
}

ReferenceSpec read_reference(Reader& r) {
  return read_one_of<ReferenceSpec>(
      r, sim::AllReferences{}, "signal", []<class P>(Reader& rr, P& p) {
        if constexpr (std::is_same_v<P, sim::SineParams>) {
          // frequency [Hz] beside omega [rad/s]: one of them (find() makes it a key here).
          if (const toml::node* f = rr.find("frequency")) {
            if (rr.has("omega"))
              rr.fail(f, "frequency", "give omega [rad/s] or frequency [Hz], not both");
            p.omega = 2.0 * std::numbers::pi *
                      rr.number("frequency", std::nullopt, Domain::kFinite, "Hz");
          }
        }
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

// channels: the plant's, or 0 when the plant could not be read (b0 is then not checked
// against it).
ControllerSpec read_controller(Reader& r, int channels) {
  ControllerSpec c;
  const std::size_t before = r.errors();
  r.attempt([&] {
    c.name = r.string("name", std::nullopt);
    if (!valid_name(c.name, false))
      r.fail(r.raw().get("name"), "name",
             "\"" + c.name +
                 "\" is not allowed; start with a letter or digit, then use letters, "
                 "digits, '_' or '-'");
  });
  r.attempt([&] { c.params.c1 = r.number("c1", std::nullopt, Domain::kPositive); });
  r.attempt([&] {
    if (const toml::node* n = r.raw().get("b0"); n && n->is_array()) {
      if (channels == 0) {
        r.find("b0");
        return;
      }
      if (channels == 1) r.fail(n, "b0", "expected a number (the plant has one channel)");
      c.b0_per_channel = r.numbers("b0", static_cast<std::size_t>(channels), Domain::kNonZero);
      c.params.b0 = c.b0_per_channel[0];
    } else {
      c.b0_from_plant = channels > 1 && !r.has("b0");
      c.params.b0 = r.number("b0", 1.0, Domain::kNonZero);
    }
  });
  r.attempt([&] { c.params.u_max = r.number("u_max", kInf, Domain::kPositiveOrInf); });
  r.attempt([&] {
    const toml::table* law = r.table("law", true);
    Reader lr = r.sub(*law, "law");
    lr.attempt([&] { c.sampled.safe = lr.boolean("sampled_safe", false); });
    read_fields(lr, c.sampled);
    c.kappa_given = lr.has("kappa");
    c.layer_given = lr.has("layer");
    lr.attempt([&] {
      for (const char* key : {"kappa", "layer"})
        if (lr.has(key) && !c.sampled.safe)
          lr.fail(lr.find(key), key,
                  "belongs to the sampled-safe cap: set sampled_safe = true with it");
      if (c.sampled.safe && c.sampled.discretization == LawDiscretization::kImplicit)
        lr.fail(lr.find("sampled_safe"), "sampled_safe",
                "choose one: the cap (sampled_safe = true, with discretization = \"explicit\") or "
                "discretization = \"implicit\", which never crosses the surface by itself");
    });
    c.law = read_law(lr);
  });
  r.attempt([&] {
    if (const toml::table* obs = r.table("observer", false)) {
      Reader orr = r.sub(*obs, "observer");
      c.observer = read_observer(orr);
    } else {
      c.observer = NoObserverParams{};
    }
  });
  r.done();
  r.give_up_if_failed(before);
  return c;
}

void read_reaching(Reader& r, Scenario& sc) {
  ReachingSpec spec;
  r.attempt([&] { spec.s0 = r.number("s0", std::nullopt, Domain::kZeroOrNormal); });
  const bool duration_read =
      r.attempt([&] { spec.duration = r.number("duration", std::nullopt, Domain::kPositive); });
  const bool sample_time_read =
      r.attempt([&] { spec.sample_time = r.number("sample_time", 1e-3, Domain::kPositive); });
  const bool times_read = duration_read && sample_time_read;
  if (times_read)
    r.attempt([&] {
      if (const double samples = spec.duration / spec.sample_time; samples > kMaxReachingSamples)
        r.fail(r.raw().get("sample_time"), "sample_time",
               "duration / sample_time = " + number_text(samples) + " samples exceeds the limit " +
                   number_text(kMaxReachingSamples) + " of a [reaching] scenario");
    });
  r.attempt([&] {
    const toml::node* laws = r.find("laws");
    const toml::array* arr = laws ? laws->as_array() : nullptr;
    if (!arr || arr->empty())
      r.fail(laws, "laws", "expected a non-empty array of tables {name = ..., type = ..., ...}");
    for (std::size_t i = 0; i < arr->size(); ++i) {
      r.attempt([&] {
        const toml::table* t = (*arr)[i].as_table();
        const std::string key = "laws[" + std::to_string(i) + "]";
        if (!t) r.fail(&(*arr)[i], key, "expected a table {name = ..., type = ..., ...}");
        Reader lr = r.sub(*t, key);
        NamedLaw nl;
        lr.attempt([&] {
          nl.name = lr.string("name", std::nullopt);
          if (!valid_name(nl.name))
            lr.fail(t->get("name"), "name",
                    "start with a letter or digit, then use letters, digits, '_', '-' or '.'");
        });
        for (const char* sampled_key : {"sampled_safe", "kappa", "layer", "discretization"})
          if (lr.has(sampled_key))
            lr.attempt([&] {
              lr.fail(lr.find(sampled_key), sampled_key,
                      "applies to a controller's law: [reaching] integrates s' = law(s) in "
                      "continuous time (the sampled map is `adrcsm band`)");
            });
        // read_law calls done(); "name" is then among the used keys.
        nl.law = read_law(lr);
        spec.laws.push_back(std::move(nl));
      });
    }
  });
  r.done();
  sc.reaching = std::move(spec);
}

// --- Sensors, actuator, disturbances -----------------------------------------------------

// A delay of at most kMaxDelaySamples (its buffer is held in memory).
void check_delay(Reader& r, double delay) {
  if (delay > sim::kMaxDelaySamples)
    r.fail(r.raw().get("delay"), "delay",
           std::to_string(static_cast<long long>(delay)) + " samples exceeds the limit " +
               std::to_string(static_cast<long long>(sim::kMaxDelaySamples)));
}

// One measured signal's table [sensor.KEY] into p (a described struct with a delay), then
// extra(reader, table) for the checks across its keys.
template <class P, class Extra>
void read_signal(Reader& r, const char* key, P& p, Extra&& extra) {
  r.attempt([&] {
    const toml::table* t = r.table(key, false);
    if (!t) return;
    Reader sr = r.sub(*t, key);
    const std::size_t before = sr.errors();
    read_fields(sr, p);
    sr.attempt([&] { check_delay(sr, p.delay); });
    extra(sr, *t);
    sr.done();
    sr.give_up_if_failed(before);
  });
}

// [sensor]: [sensor.y] and [sensor.y_dot].
void read_sensor(Reader& r, sim::InstrumentsSpec& spec) {
  read_signal(r, "y", spec.y, [](Reader& yr, const toml::table& t) {
    if (yr.has("quantization") && yr.has("counts_per_rev"))
      yr.attempt([&] {
        yr.fail(t.get("counts_per_rev"), "counts_per_rev",
                "give quantization (a step) or counts_per_rev (an encoder), not both");
      });
  });
  read_signal(r, "y_dot", spec.y_dot, [&](Reader& vr, const toml::table& t) {
    if (spec.y_dot.source != sim::RateSource::kDifference) return;
    for (const char* key : {"noise", "quantization", "bias", "delay"})
      if (vr.has(key))
        vr.attempt([&] {
          vr.fail(t.get(key), key,
                  "applies to source = \"measured\"; the difference of y has y's noise, "
                  "quantisation, bias and delay ([sensor.y])");
        });
  });
  r.done();
}

void read_actuator(Reader& r, sim::InstrumentsSpec& spec) {
  const std::size_t before = r.errors();
  read_fields(r, spec.actuator);
  r.attempt([&] { check_delay(r, spec.actuator.delay); });
  r.done();
  r.give_up_if_failed(before);
}

// [disturbance]: input and output, expressions in t, pi and the [plant.parameters]; the
// parameters they use are added to `used`.
void read_disturbance(Reader& r, sim::InstrumentsSpec& spec, std::set<std::string>& used) {
  sim::DisturbanceParams& d = spec.disturbance;
  for (auto [key, out] : {std::pair{"input", &d.input}, std::pair{"output", &d.output},
                          std::pair{"output_dot", &d.output_dot}})
    r.attempt([&, key = key, out = out] {
      *out = r.string(key, "");
      if (r.has(key) && out->find_first_not_of(" \t") == std::string::npos)
        r.fail(r.raw().get(key), key, "expected an expression in t (\"0.2 * (t >= 2)\")");
    });
  if (!d.output_dot.empty() && d.output.empty())
    r.attempt([&] {
      r.fail(r.raw().get("output_dot"), "output_dot", "is the rate of output; give output too");
    });
  // Compiled as the simulator compiles them (ExpressionError names input, output or
  // output_dot), for the parameters they use.
  auto compile = [&](const std::string& text, const std::string& rate, const char* key,
                     const char* rate_key) {
    if (text.empty()) return;
    r.attempt([&] {
      try {
        const sim::ExpressionReference signal(text, rate, "", spec.parameters,
                                              {key, rate_key, key});
        const auto in_it = signal.used_parameters();
        used.insert(in_it.begin(), in_it.end());
      } catch (const sim::ExpressionError& e) {
        r.fail(r.raw().get(e.which), e.which, e.what());
      }
    });
  };
  compile(d.input, "", "input", "input");
  compile(d.output, d.output_dot, "output", "output_dot");
  r.done();
}

// The three tables, and what of them continuous mode cannot have.
void read_instruments(Reader& r, Scenario& sc, bool continuous, std::set<std::string>& used) {
  sim::InstrumentsSpec& spec = sc.instruments;
  spec.parameters = sc.plant_parameters;
  const toml::table *sensor = nullptr, *actuator = nullptr, *disturbance = nullptr;
  r.attempt([&] {
    if ((sensor = r.table("sensor", false))) {
      Reader sr = r.sub(*sensor, "sensor");
      read_sensor(sr, spec);
    }
  });
  r.attempt([&] {
    if ((actuator = r.table("actuator", false))) {
      Reader ar = r.sub(*actuator, "actuator");
      read_actuator(ar, spec);
    }
  });
  r.attempt([&] {
    if ((disturbance = r.table("disturbance", false))) {
      Reader dr = r.sub(*disturbance, "disturbance");
      read_disturbance(dr, spec, used);
    }
  });
  if (!continuous) return;
  constexpr const char* kWhy =
      " acts at the samples; simulation.mode = \"continuous\" has none (its controller reads the "
      "true outputs)";
  if (sensor) r.attempt([&] { r.fail(sensor, "sensor", std::string("the sensor layer") + kWhy); });
  if (actuator)
    for (const char* key : {"rate_limit", "dead_zone", "delay"})
      if (actuator->contains(key))
        r.attempt([&] {
          r.fail(actuator->get(key), std::string("actuator.") + key,
                 std::string("the actuator's ") + key + kWhy);
        });
  if (disturbance && disturbance->contains("output"))
    r.attempt([&] {
      r.fail(disturbance->get("output"), "disturbance.output",
             std::string("the output disturbance") + kWhy);
    });
}

// What makes the RK4 step of sample_time T stable on a plant whose stable step is `limit`:
// enough substeps, or, when even kMaxSubsteps is not, a shorter sample time.
std::string substeps_advice(double T, double limit) {
  const double needed = std::ceil(T / limit);
  if (needed <= static_cast<double>(kMaxSubsteps))
    return "use substeps >= " + std::to_string(static_cast<long>(needed));
  return "no substeps up to " + std::to_string(kMaxSubsteps) +
         " is enough: use sample_time <= " + number_text(limit * kMaxSubsteps) + " s";
}

// --set overrides applied to root, in order. One key set twice, in any spelling
// (controller.BRL.c1 and controller[0].c1), is an error naming both: which of the two was
// meant is not ours to guess.
void apply_overrides(toml::table& root, const std::vector<std::string>& overrides,
                     Diagnostics& diag) {
  std::map<std::string, std::string> set_by;
  for (const auto& o : overrides) {
    try {
      const std::string target = apply_override(root, o);
      if (const auto [it, fresh] = set_by.emplace(target, o); !fresh)
        diag.add("--set " + o + ": " + target + kSetAlready + it->second);
    } catch (const ScenarioError& e) {
      diag.add(e);
    }
  }
}

// name, description and [paper].
void read_header(Reader& r, const toml::table& root, Scenario& sc) {
  r.attempt([&] {
    sc.name = r.string("name", std::nullopt);
    if (!valid_name(sc.name))
      r.fail(root.get("name"), "name",
             "start with a letter or digit, then use letters, digits, '_', '-' or '.'");
  });
  r.attempt([&] { sc.description = r.string("description", ""); });
  r.attempt([&] {
    if (const toml::table* paper = r.table("paper", false)) {
      Reader pr = r.sub(*paper, "paper");
      read_paper(pr, sc);
    }
  });
}

// [plot]: the units on the axes.
void read_plot(Reader& r, Scenario& sc) {
  r.attempt([&] {
    const toml::table* plot = r.table("plot", false);
    if (!plot) return;
    Reader pr = r.sub(*plot, "plot");
    auto unit = [&](const char* key, std::string& out) {
      pr.attempt([&] {
        const std::string v = pr.string(key, out);
        if (v.find_first_not_of(" \t") == std::string::npos)
          pr.fail(plot->get(key), key, "expected a non-empty string (the unit's name on the axes)");
        out = v;
      });
    };
    unit("output_unit", sc.plot.output_unit);
    unit("input_unit", sc.plot.input_unit);
    unit("time_unit", sc.plot.time_unit);
    pr.done();
  });
}

// [simulation]; whether it was read without an error.
bool read_simulation(Reader& r, Scenario& sc) {
  bool simulation_read = false;
  r.attempt([&] {
    Reader sr = r.sub(*r.table("simulation", true), "simulation");
    const std::size_t before = r.errors();
    auto& s = sc.simulation;
    const bool duration_read =
        sr.attempt([&] { s.duration = sr.number("duration", std::nullopt, Domain::kPositive); });
    const bool sample_time_read = sr.attempt(
        [&] { s.sample_time = sr.number("sample_time", std::nullopt, Domain::kPositive); });
    const bool times_read = duration_read && sample_time_read;
    sr.attempt([&] { s.substeps = sr.integer("substeps", 1, 1, kMaxSubsteps); });
    sr.attempt([&] {
      s.mode = sr.string("mode", "sampled", {"sampled", "continuous"}) == "sampled"
                   ? sim::Mode::kSampled
                   : sim::Mode::kContinuous;
    });
    sr.attempt([&] { s.state_bound = sr.number("state_bound", 1e8, Domain::kPositive); });
    sr.attempt(
        [&] { s.seed = static_cast<std::uint64_t>(sr.number("seed", 1.0, Domain::kWholeNumber)); });
    if (times_read)
      sr.attempt([&] {
        const double samples = s.duration / s.sample_time;
        if (samples > kMaxSamples)
          sr.fail(sr.raw().get("sample_time"), "sample_time",
                  "duration / sample_time = " + number_text(samples) +
                      " samples exceeds the limit " + number_text(kMaxSamples));
        if (std::lround(samples) < 1)
          sr.fail(sr.raw().get("duration"), "duration", "shorter than one sample_time");
      });
    sr.done();
    simulation_read = r.errors() == before;
  });
  return simulation_read;
}

// The RK4 step sample_time / substeps against the plant's largest stable step (a stiff
// plant: the joint pair's smoothed friction, or the actuator's lag integrated with it).
void check_plant_step(Reader& r, const toml::table& root, const Scenario& sc,
                      const sim::Plant& plant, const std::string& path) {
  r.attempt([&] {
    const double step = sc.simulation.sample_time / sc.simulation.substeps,
                 limit = plant.max_stable_step();
    if (step <= limit) return;
    // The actuator's lag, integrated with the plant, may be what sets the limit.
    if (const double tau = sc.instruments.actuator.time_constant;
        tau > 0 && limit == sim::ActuatedPlant::lag_step_limit(tau)) {
      const toml::table& a = *root.get_as<toml::table>("actuator");
      Reader(a, "actuator", path)
          .fail(a.get("time_constant"), "time_constant",
                number_text(tau) +
                    " s: the lag is integrated with the plant, and its RK4 step "
                    "sample_time / substeps = " +
                    number_text(step) + " s exceeds 2.5 tau = " + number_text(limit) + " s; " +
                    substeps_advice(sc.simulation.sample_time, limit));
    }
    const toml::table& sim_table = *root.get_as<toml::table>("simulation");
    const toml::node* n = sim_table.get("substeps");
    Reader(sim_table, "simulation", path)
        .fail(n ? n : sim_table.get("sample_time"), n ? "substeps" : "sample_time",
              "the RK4 step sample_time / substeps = " + number_text(step) +
                  " s exceeds the plant's stable step " + number_text(limit) + " s; " +
                  substeps_advice(sc.simulation.sample_time, limit));
  });
}

// [plant], then the sensor, actuator and disturbance layer around it; the plant (none where
// [plant] had an error; without the layer where the layer had one).
std::unique_ptr<sim::Plant> read_plant_and_layer(Reader& r, const toml::table& root, Scenario& sc) {
  std::unique_ptr<sim::Plant> plant;
  std::set<std::string> used_parameters;
  r.attempt([&] {
    Reader pr = r.sub(*r.table("plant", true), "plant");
    read_plant(pr, sc, used_parameters);
    plant = make_plant(sc.plant);
  });
  bool instruments_read = false;
  if (!plant)  // the layer's tables are not read without a plant, and are no unknown keys
    for (const char* key : {"sensor", "actuator", "disturbance"}) r.find(key);
  if (plant)
    instruments_read = r.attempt([&] {
      const std::size_t before = r.errors();
      read_instruments(r, sc, sc.simulation.mode == sim::Mode::kContinuous, used_parameters);
      if (r.errors() != before) throw Recorded{};
      // The lag joins the plant's state: its RK4 step limit is the wrapped plant's.
      if (sc.instruments.wraps_plant()) plant = make_plant(sc);
    });
  if (plant && instruments_read)
    r.attempt([&] {
      Reader pr = r.sub(*root.get_as<toml::table>("plant"), "plant");
      check_parameters_used(pr, sc, used_parameters);
    });
  return plant;
}

// The [[controller]] tables: names unique, and the model observer only on a plant that
// knows e3.
void read_controllers(Reader& r, Scenario& sc, const sim::Plant* plant, const std::string& path,
                      Diagnostics& diag) {
  r.attempt([&] {
    const toml::node* n = r.find("controller");
    const toml::array* arr = n ? n->as_array() : nullptr;
    if (!arr || arr->empty()) r.fail(n, "controller", "expected one or more [[controller]] tables");
    std::set<std::string> names;
    for (std::size_t i = 0; i < arr->size(); ++i) {
      r.attempt([&] {
        const std::string key = "controller[" + std::to_string(i) + "]";
        const toml::table* t = (*arr)[i].as_table();
        if (!t) r.fail(&(*arr)[i], key, "expected a table");
        Reader cr(*t, key, path, &diag);
        ControllerSpec c = read_controller(cr, plant ? plant->channels() : 0);
        if (!names.insert(c.name).second)
          cr.fail(t->get("name"), "name", "\"" + c.name + "\" is used by another controller");
        if (sim::observer_reads_model_e3(c.observer) && plant && !plant->knows_e3())
          cr.fail(t->get("observer"), "observer",
                  std::string("\"") + sim::config_key(c.observer) +
                      "\" needs the plant's g' (set plant.g_dot) when g is not constant");
        sc.controllers.push_back(std::move(c));
      });
    }
  });
}

// [metrics], checked against the run's duration where [simulation] was read.
void read_metrics(Reader& r, Scenario& sc, bool simulation_read) {
  // Default steady window: the last 2 s, or the whole run when it is shorter.
  sc.metrics.steady_window = std::min(2.0, sc.simulation.duration);
  r.attempt([&] {
    const toml::table* m = r.table("metrics", false);
    if (!m || !simulation_read) return;  // the window is checked against the run
    Reader mr = r.sub(*m, "metrics");
    auto& mc = sc.metrics;
    const bool steady_read = mr.attempt([&] {
      mc.steady_window = mr.number("steady_window", mc.steady_window, Domain::kPositive);
    });
    mr.attempt(
        [&] { mc.reaching_tolerance = mr.number("reaching_tolerance", 1e-2, Domain::kPositive); });
    // The band of settling_time and first_entry_time: absolute, or relative to the
    // reference's peak-to-peak (the default, 2 %); one of the two.
    mr.attempt([&] {
      mc.band = mr.number("band", mc.band, Domain::kPositive, "output units");
      if (mr.has("band") && mr.has("band_relative"))
        mr.fail(m->get("band_relative"), "band_relative",
                "give either band (absolute) or band_relative (a fraction of the reference's "
                "peak-to-peak), not both");
    });
    mr.attempt([&] {
      mc.band_relative = mr.number("band_relative", mc.band_relative, Domain::kPositive);
    });
    bool window_read = true;
    if (mr.find("window"))  // find(): window is a key here even where absent
      window_read = mr.attempt([&] {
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
      });
    if (steady_read && window_read)
      mr.attempt([&] {
        if (mr.has("window") &&
            mc.steady_window > std::min(mc.window_end, sc.simulation.duration) - mc.window_start)
          mr.fail(m->get("steady_window"), "steady_window",
                  number_text(mc.steady_window) + " is longer than the metrics window [" +
                      number_text(mc.window_start) + ", " +
                      number_text(std::min(mc.window_end, sc.simulation.duration)) + "]");
        if (mc.steady_window > sc.simulation.duration)
          mr.fail(m->get("steady_window"), "steady_window",
                  number_text(mc.steady_window) + " is longer than simulation.duration = " +
                      number_text(sc.simulation.duration));
      });
    mr.done();
  });
}

// Validates one parsed file with the overrides applied to its (own copy of the) table, and
// throws one ScenarioError of every error found, one a line, in the order of the file's
// tables. A table or value that has an error is not used further, so that one fault is one
// error, not a cascade.
Scenario from_table(toml::table root, const std::filesystem::path& file,
                    const std::vector<std::string>& overrides) {
  const std::string path = file.string();
  Diagnostics diag;
  apply_overrides(root, overrides, diag);
  Scenario sc;
  sc.file = file;
  Reader r(root, "", path, &diag);
  read_header(r, root, sc);
  read_plot(r, sc);
  const toml::table* reaching = nullptr;
  r.attempt([&] { reaching = r.table("reaching", false); });
  if (reaching) {
    Reader rr = r.sub(*reaching, "reaching");
    read_reaching(rr, sc);
    r.done();
    diag.raise(path);
    return sc;
  }
  const bool simulation_read = read_simulation(r, sc);
  const std::unique_ptr<sim::Plant> plant = read_plant_and_layer(r, root, sc);
  if (plant && simulation_read) check_plant_step(r, root, sc, *plant, path);
  r.attempt([&] {
    Reader rr = r.sub(*r.table("reference", true), "reference");
    sc.reference = read_reference(rr);
  });
  read_controllers(r, sc, plant.get(), path, diag);
  read_metrics(r, sc, simulation_read);
  r.attempt([&] { read_band_study(r, sc); });
  r.attempt([&] { read_noise_study(r, sc); });
  r.attempt([&] { read_targets(r, sc); });
  r.done();
  diag.raise(path);
  for (auto& c : sc.controllers) resolve_sampled(c, sc.instruments, sc.simulation.sample_time);
  return sc;
}

}  // namespace

void resolve_sampled(ControllerSpec& c, const sim::InstrumentsSpec& instruments, double T) {
  SensorNoise<double> noise = instruments.noise(T);
  if (sim::observer_estimates_rate(c.observer)) noise.y_dot_step = noise.y_dot_sd = 0.0;
  c.sampled = with_recommended_cap(c.sampled, c.kappa_given, c.layer_given, c.params.c1, noise);
}

Scenario load(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  return from_table(parse(file.string()), file, overrides);
}

Scenario load_text(const std::string& text, const std::filesystem::path& file,
                   const std::vector<std::string>& overrides) {
  return from_table(parse_text(text, file.string()), file, overrides);
}

ScenarioFile::ScenarioFile(const std::filesystem::path& file)
    : file_(file), text_(read_text(file.string())) {
  parse_text(text_, file_.string());  // a syntax error is the file's, reported once here
}

Scenario ScenarioFile::load(const std::vector<std::string>& overrides) const {
  return load_text(text_, file_, overrides);
}

}  // namespace adrcsm::scenario
