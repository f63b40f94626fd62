// adrcsm scenario files: the [[controller]] tables: gains, the law with its sampled form, and
// the observer.
#include <toml++/toml.h>

#include <limits>
#include <set>
#include <string>

#include "reader.hpp"
#include "sections.hpp"

namespace adrcsm::scenario {
namespace {

using detail::read_law;
using detail::valid_name;

constexpr double kInf = std::numeric_limits<double>::infinity();

sim::ObserverConfig read_observer(Reader& r) {
  return read_one_of<sim::ObserverConfig>(r, AllObservers<double>{});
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

}  // namespace

sim::LawConfig detail::read_law(Reader& r) {
  return read_one_of<sim::LawConfig>(r, AllLaws<double>{});
}

void detail::read_controllers(Reader& r, Scenario& sc, const sim::Plant* plant,
                              const std::string& path, Diagnostics& diag) {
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

}  // namespace adrcsm::scenario
