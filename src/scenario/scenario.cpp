// adrcsm scenario files: one scenario's reader: --set applied, then the sections in the
// order of the file (the plant and its layer in plant_reader.cpp, the controllers in
// controller_reader.cpp), every error of the file in one ScenarioError.
#include "scenario.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <numbers>

#include "factories.hpp"
#include "overrides.hpp"
#include "reader.hpp"
#include "report_keys.hpp"
#include "sections.hpp"

namespace adrcsm::scenario {
namespace {

using detail::check_plant_step;
using detail::read_controllers;
using detail::read_law;
using detail::read_plant_and_layer;
using detail::valid_name;

// The data reference's file, relative to the scenario's directory: its rows, or an error at
// reference.file naming the file's line; its columns as `derivatives` needs them.
void read_data_file(Reader& r, sim::DataReferenceParams& p) {
  p.file = r.string("file", std::nullopt);
  std::filesystem::path path(p.file);
  if (path.is_relative()) path = std::filesystem::path(r.file()).parent_path() / path;
  const toml::node* node = r.raw().get("file");
  try {
    p.data = std::make_shared<const sim::ReferenceData>(sim::read_reference_data(path.string()));
  } catch (const sim::ReferenceDataError& e) {
    r.fail(node, "file",
           path.string() + (e.line > 0 ? ":" + std::to_string(e.line) : "") + ": " + e.what());
  }
  const bool has_columns = !p.data->xd_dot.empty();
  if (p.derivatives == sim::DataDerivatives::kColumns && !has_columns)
    r.fail(node, "file",
           path.string() +
               " has the columns t,xd; derivatives = \"columns\" needs "
               "t,xd,xd_dot,xd_ddot (or derivatives = \"prefilter\")");
  if (p.derivatives == sim::DataDerivatives::kPrefilter && has_columns)
    r.fail(node, "file",
           path.string() +
               " has xd_dot and xd_ddot columns, which derivatives = \"prefilter\" "
               "would ignore: set derivatives = \"columns\", or drop them");
  if (p.derivatives == sim::DataDerivatives::kPrefilter)  // once, for every run of it
    p.states = std::make_shared<const std::vector<std::array<double, 3>>>(
        sim::prefilter_states(*p.data, p.bandwidth));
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
        if constexpr (std::is_same_v<P, sim::DataReferenceParams>) read_data_file(rr, p);
      });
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
        lr.refuse({"sampled_safe", "kappa", "layer", "discretization"},
                  "applies to a controller's law: [reaching] integrates s' = law(s) in "
                  "continuous time (the sampled map is `adrcsm band`)");
        // read_law calls done(); "name" is then among the used keys.
        nl.law = read_law(lr);
        spec.laws.push_back(std::move(nl));
      });
    }
  });
  r.done();
  sc.reaching = std::move(spec);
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
