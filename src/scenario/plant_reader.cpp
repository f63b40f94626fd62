// adrcsm scenario files: [plant] (its model, [plant.parameters] and the model's own keys)
// and the sensor, actuator and disturbance layer around it.
#include <toml++/toml.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "factories.hpp"
#include "reader.hpp"
#include "sections.hpp"
#include "sim/instruments.hpp"

namespace adrcsm::scenario {
namespace {

// --- The plant --------------------------------------------------------------------------------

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

// An error at each key of P that an earlier version had (Describe<P>::kMoved), saying why
// (kMovedWhy) and where it went.
template <class P>
void refuse_moved(Reader& r) {
  if constexpr (requires { Describe<P>::kMoved; })  // then kMovedWhy must be there too
    for (const auto& moved : Describe<P>::kMoved) {
      const char *old_key = moved.first, *new_key = moved.second;  // (clang 14 captures no binding)
      if (r.has(old_key))  // find() only then: an absent one is no key to suggest
        if (const toml::node* n = r.find(old_key))
          r.attempt([&] {
            r.fail(n, old_key,
                   std::string(Describe<P>::kMovedWhy) + ": give " + new_key +
                       " (docs/scenarios.md, [sensor])");
          });
    }
}

// The keys of plant model T: its fields, then (when they are all in range) the check across
// fields and the expressions, whose [plant.parameters] are added to `used`.
template <sim::PlantModel T>
typename T::Params read_model(Reader& r, const sim::Parameters& params,
                              std::set<std::string>& used) {
  using P = typename T::Params;
  P p{};
  const std::size_t before = r.errors();
  refuse_moved<P>(r);
  read_fields(r, p);
  r.give_up_if_failed(before);
  if constexpr (requires { p.validate(); })
    if (const ParamError e = p.validate())  // the check across fields (the joint pair's inertia)
      r.fail(r.raw().get(e.name), e.name,
             number_text(e.value) + " is outside the allowed range " + e.allowed);
  if constexpr (requires { T::problem(p); })
    if (const auto [key, message] = T::problem(p); !key.empty())
      r.fail(r.raw().get(key), key, message);  // sizes that disagree, a relative degree
  if constexpr (requires { T::bind(p, params); }) {
    try {
      const auto in_expressions = T::bind(p, params);
      used.insert(in_expressions.begin(), in_expressions.end());
    } catch (const sim::ExpressionError& err) {
      r.fail(r.raw().get(err.which), err.which, err.what());
    }
  }
  return p;
}

// The [plant] table into sc.plant and sc.plant_parameters; the parameters that its
// expressions use are added to `used`.
void read_plant(Reader& r, Scenario& sc, std::set<std::string>& used) {
  const std::string model = r.string("model", std::nullopt, keys_of(sim::AllPlants{}));
  const std::size_t before = r.errors();
  r.attempt([&] { sc.plant_parameters = read_parameters(r); });
  r.accept_expressions(sc.plant_parameters, used);
  with_key(model, sim::AllPlants{}, [&]<class T>(std::type_identity<T>) {
    r.attempt([&] { sc.plant = read_model<T>(r, sc.plant_parameters, used); });
  });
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
  read_signal(r, "y_dot", spec.y_dot, [&](Reader& vr, const toml::table&) {
    if (spec.y_dot.source != sim::RateSource::kDifference) return;
    vr.refuse({"noise", "quantization", "bias", "delay"},
              "applies to source = \"measured\"; the difference of y has y's noise, "
              "quantisation, bias and delay ([sensor.y])");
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

// integration = "exact" where the input is not held over a step (`why`): an error at it.
void refuse_exact(Reader& r, const std::string& why) {
  Reader pr = r.sub(*r.table("plant", true), "plant");
  pr.fail(pr.find("integration"), "integration",
          "\"exact\" is the map of an input held over each step, and " + why +
              " varies the input within it: use \"rk4\"");
}

}  // namespace

void detail::check_plant_step(Reader& r, const toml::table& root, const Scenario& sc,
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

std::unique_ptr<sim::Plant> detail::read_plant_and_layer(Reader& r, const toml::table& root,
                                                         Scenario& sc) {
  std::unique_ptr<sim::Plant> plant;
  std::set<std::string> used_parameters;
  r.attempt([&] {
    Reader pr = r.sub(*r.table("plant", true), "plant");
    read_plant(pr, sc, used_parameters);
    plant = make_plant(sc.plant);
    for (int c = 0; c < plant->channels(); ++c) sc.channel_names.push_back(plant->channel_name(c));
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
      if (sc.instruments.wraps_plant()) {
        if (plant->exact_for_held_input())
          refuse_exact(r, "an actuator lag or an input disturbance");
        plant = make_plant(sc);
      }
      if (plant->exact_for_held_input() && sc.simulation.mode == sim::Mode::kContinuous)
        refuse_exact(r, "continuous mode");
    });
  if (plant && instruments_read)
    r.attempt([&] {
      Reader pr = r.sub(*root.get_as<toml::table>("plant"), "plant");
      check_parameters_used(pr, sc, used_parameters);
    });
  return plant;
}

}  // namespace adrcsm::scenario
