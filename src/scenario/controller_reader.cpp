// adrcsm scenario files: the [[controller]] tables: gains, the law with its sampled form, and
// the observer.
#include <toml++/toml.h>

#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <type_traits>

#include "reader.hpp"
#include "sections.hpp"

namespace adrcsm::scenario {
namespace {

using detail::read_law;
using detail::valid_name;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

sim::ObserverConfig read_observer(Reader& r) {
  return read_one_of<sim::ObserverConfig>(r, AllObservers<double>{});
}

// The observer table with its poles at -omega_o (bandwidth.omega_o): RESO's and LESO's
// omega0, USDE's k = 1 / omega_o, added to a copy of the table; an error where the observer
// has no bandwidth or sets it itself. A type that is not an observer's is left to the reader.
toml::table with_observer_bandwidth(Reader& r, const toml::table& obs, double omega_o) {
  toml::table out = obs;
  const std::optional<std::string> type = obs["type"].value<std::string>();
  if (!type) return out;
  with_key(*type, AllObservers<double>{}, [&]<class O>(std::type_identity<O>) {
    using P = typename O::Params;
    auto set = [&](const char* key, double value, const char* note) {
      if (r.has(key))
        r.fail(r.find(key), key, std::string("given twice: here and as bandwidth.omega_o") + note);
      out.insert(key, value);
    };
    if constexpr (requires(P p) { p.omega0; })
      set("omega0", omega_o, "");
    else if constexpr (std::is_same_v<P, UsdeParams<double>>)
      set("k", 1.0 / omega_o, " (k = 1 / omega_o)");
    else
      r.fail(r.find("type"), "type",
             "\"" + *type + "\" has no bandwidth for bandwidth.omega_o (reso, leso and usde have)");
  });
  return out;
}

// c1, or bandwidth = { omega_c, omega_o }: c1 = omega_c; returns omega_o, the observer's
// bandwidth (NaN where not given).
double read_surface_gain(Reader& r, double& c1) {
  double omega_o = kNaN;
  r.attempt([&] {
    const toml::table* bandwidth = r.table("bandwidth", false);
    if (!bandwidth) {
      c1 = r.number("c1", std::nullopt, Domain::kPositive);
      return;
    }
    Reader br = r.sub(*bandwidth, "bandwidth");
    br.attempt([&] { c1 = br.number("omega_c", std::nullopt, Domain::kPositive, "rad/s"); });
    br.attempt([&] {
      if (br.find("omega_o"))  // find() makes it a key here, for the allowed keys
        omega_o = br.number("omega_o", std::nullopt, Domain::kPositive, "rad/s");
    });
    br.done();
    if (r.has("c1"))
      r.fail(r.find("c1"), "c1", "give c1 or bandwidth.omega_c, not both (omega_c sets c1)");
  });
  return omega_o;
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
  const toml::node* bandwidth = r.raw().get("bandwidth");
  const double omega_o = read_surface_gain(r, c.params.c1);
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
      if (std::isnan(omega_o)) {
        c.observer = read_observer(orr);
      } else {
        const toml::table with = with_observer_bandwidth(orr, *obs, omega_o);
        Reader wr = r.sub(with, "observer");
        c.observer = read_observer(wr);
      }
    } else {
      c.observer = NoObserverParams{};
      if (!std::isnan(omega_o))
        r.fail(bandwidth, "bandwidth",
               "omega_o is the observer's bandwidth, and this controller has no observer");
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
