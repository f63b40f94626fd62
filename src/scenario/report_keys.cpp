#include "report_keys.hpp"

#include <algorithm>

namespace adrcsm::scenario {

void read_paper(Reader& r, Scenario& sc) {
  for (auto&& [k, v] : r.raw()) {
    const std::string key(k.str());
    if (key == "source") {
      r.attempt([&] { sc.paper_source = r.string("source", ""); });
      continue;
    }
    if (key == "error_unit") {
      r.attempt([&] { sc.paper_error_unit = r.string("error_unit", "rad", {"rad", "deg"}); });
      continue;
    }
    r.find(key);
    const toml::node* node = &v;  // clang 14 cannot capture a structured binding
    const toml::table* t = node->as_table();
    if (!t) {
      r.attempt([&] {
        r.fail(node, key, "expected a table of the paper's metric values for controller " + key);
      });
      continue;
    }
    for (auto&& [mk, mv] : *t) {
      const toml::node* value = &mv;
      const std::string metric(mk.str());
      r.attempt([&] {
        const auto num = value->value<double>();
        if (!value->is_number() || !num) r.fail(value, key + "." + metric, "expected a number");
        sc.paper_values[key][metric] = *num;
      });
    }
  }
}

// [band_study] sample_times = [T1, T2, ...]: the runner also runs every controller at each
// T and writes the band of s it sees beside the one adrcsm/band.hpp computes.
void read_band_study(Reader& r, Scenario& sc) {
  const toml::table* t = r.table("band_study", false);
  if (!t) return;
  Reader br = r.sub(*t, "band_study");
  if (r.has("reaching"))
    br.fail(nullptr, "sample_times", "applies to closed-loop scenarios, not to [reaching]");
  br.attempt([&] {
    const toml::node* n = br.find("sample_times");
    const toml::array* a = n ? n->as_array() : nullptr;
    const char* allowed = "an array of 1 to 64 sample times in (0, inf) [s]";
    if (!n) br.missing("sample_times", allowed);
    if (!a || a->empty() || a->size() > 64)
      br.fail(n, "sample_times", std::string("expected ") + allowed);
    for (const auto& e : *a) {
      const auto v = e.value<double>();
      if (!e.is_number() || !v || !in_domain(*v, Domain::kPositive))
        br.fail(&e, "sample_times", std::string("expected ") + allowed);
      if (*v * kMaxSamples < sc.simulation.duration)
        br.fail(&e, "sample_times",
                number_text(*v) + " s gives more than " + number_text(kMaxSamples) +
                    " samples in simulation.duration");
      sc.band_study.push_back(*v);
    }
  });
  br.done();
}

// [noise_study] y_dot_noise = [sd1, sd2, ...]: the runner also runs every controller with
// sensor.y_dot.noise at each sd (the sampled-safe rule resolved again for it) and writes its
// metrics at each.
void read_noise_study(Reader& r, Scenario& sc) {
  const toml::table* t = r.table("noise_study", false);
  if (!t) return;
  Reader nr = r.sub(*t, "noise_study");
  if (r.has("reaching"))
    nr.fail(nullptr, "y_dot_noise", "applies to closed-loop scenarios, not to [reaching]");
  nr.attempt([&] {
    const toml::node* n = nr.find("y_dot_noise");
    const toml::array* a = n ? n->as_array() : nullptr;
    const char* allowed = "an array of 1 to 16 standard deviations in [0, inf) [output units/s]";
    if (!n) nr.missing("y_dot_noise", allowed);
    if (!a || a->empty() || a->size() > 16)
      nr.fail(n, "y_dot_noise", std::string("expected ") + allowed);
    if (sc.instruments.y_dot.source != sim::RateSource::kMeasured)
      nr.fail(n, "y_dot_noise",
              "varies the noise of a measured rate: sensor.y_dot.source is \"difference\"");
    if (sc.simulation.mode != sim::Mode::kSampled)
      nr.fail(n, "y_dot_noise",
              "the sensors act at samples: simulation.mode = \"continuous\" has none");
    for (const auto& e : *a) {
      const auto v = e.value<double>();
      if (!e.is_number() || !v || !in_domain(*v, Domain::kNonNegative))
        nr.fail(&e, "y_dot_noise", std::string("expected ") + allowed);
      if (std::find(sc.noise_study.begin(), sc.noise_study.end(), *v) != sc.noise_study.end())
        nr.fail(&e, "y_dot_noise", number_text(*v) + " is given twice");
      sc.noise_study.push_back(*v);
    }
  });
  nr.done();
}

// [[target]] metric = "tv_u", controller = "BRL-safe", reference = "SPRL", at_most = 2.0:
// a ratio the reproduction report checks and prints.
void read_targets(Reader& r, Scenario& sc) {
  const toml::node* n = r.find("target");
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a) r.fail(n, "target", "expected [[target]] tables");
  std::vector<std::string> metrics, names;
  for (const auto& m : sim::kMetricColumns) metrics.emplace_back(m.name);
  for (const auto& c : sc.controllers) names.push_back(c.name);
  for (std::size_t i = 0; i < a->size(); ++i)
    r.attempt([&] {
      const std::string key = "target[" + std::to_string(i) + "]";
      const toml::table* t = (*a)[i].as_table();
      if (!t) r.fail(&(*a)[i], key, "expected a table {metric, controller, reference, at_most}");
      Reader tr = r.sub(*t, key);
      Target target;
      tr.attempt([&] { target.metric = tr.string("metric", std::nullopt, metrics); });
      tr.attempt([&] { target.controller = tr.string("controller", std::nullopt, names); });
      tr.attempt([&] { target.reference = tr.string("reference", std::nullopt, names); });
      tr.attempt([&] { target.at_most = tr.number("at_most", std::nullopt, Domain::kPositive); });
      tr.done();
      sc.targets.push_back(target);
    });
}

}  // namespace adrcsm::scenario
