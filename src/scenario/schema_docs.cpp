#include "schema_docs.hpp"

#include <set>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include "adrcsm/controller.hpp"
#include "adrcsm/describe.hpp"
#include "adrcsm/observers.hpp"
#include "adrcsm/reaching_laws.hpp"
#include "reader.hpp"
#include "sim/instruments.hpp"
#include "sim/plants.hpp"
#include "sim/reference.hpp"

namespace adrcsm::scenario {
namespace {

/// Text safe inside a table cell: a '|' would end the cell.
std::string cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string quoted(const char* text) { return std::string("\"") + text + "\""; }

/// "a" or "b"; "a", "b" or "c".
template <class F>
std::string choice_list(const F& f) {
  std::string out;
  for (std::size_t i = 0; i < f.choices.size(); ++i) {
    if (i > 0) out += i + 1 == f.choices.size() ? " or " : ", ";
    out += quoted(f.choices[i].text);
  }
  return out;
}

template <class F>
constexpr bool is_number_field() {
  return kIsNumberField<std::decay_t<F>>;
}

/// What f allows, its unit and its default in P{}, as the tables write them.
struct FieldText {
  std::string allowed, unit, def;
};
template <Described P, class F>
FieldText field_text(const F& f) {
  const P defaults{};
  using Field = std::decay_t<F>;
  if constexpr (kIsNumberField<Field>)
    return {domain_text(f.domain), f.unit,
            f.required ? std::string("required")
                       : number_text(static_cast<double>(defaults.*(f.member)))};
  else if constexpr (kIsArrayField<Field>) {
    std::string def;
    for (const auto v : defaults.*(f.member))
      def += (def.empty() ? "[" : ", ") + number_text(static_cast<double>(v));
    return {std::to_string(Field::kSize) + " numbers, each " + domain_text(f.domain), f.unit,
            def + "]"};
  } else if constexpr (kIsListField<Field>) {
    using S = std::decay_t<decltype(defaults.*(f.member))>;
    const std::string n = std::to_string(f.max_size);
    const std::string numbers = n == "1" ? "1 number" : "1 to " + n + " numbers";
    std::string def = f.required ? "required" : "";
    if (!f.required) {
      for (const auto& v : defaults.*(f.member)) {
        if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>)
          def += (def.empty() ? "[" : ", ") + number_text(v);
      }
      def = def.empty() ? "zeros" : def + "]";
    }
    if constexpr (requires { typename S::value_type::value_type; })
      return {"a matrix: 1 to " + n + " rows of " + numbers + " or expressions", "", def};
    else
      return {numbers + " or expressions", "", def};
  } else if constexpr (kIsTextField<Field>)
    return {"a string", "",
            f.required ? std::string("required") : quoted((defaults.*(f.member)).c_str())};
  else
    return {choice_list(f), "", quoted(f.text_of(defaults.*(f.member)))};
}

/// All keys of P on one line: `epsilon` (5) in (0, inf) [1/s]; `form` ("a" or "b", default "a").
template <Described P>
std::string keys_cell() {
  std::string out;
  for_each_field<P>([&](const auto& f) {
    if (!out.empty()) out += "; ";
    out += std::string("`") + f.name + "` (";
    const FieldText t = field_text<P>(f);
    if constexpr (is_number_field<decltype(f)>() || kIsArrayField<std::decay_t<decltype(f)>>) {
      out += t.def + ") in " + t.allowed;
      if (!t.unit.empty()) out += " [" + t.unit + "]";
    } else {
      out += t.allowed + (t.def == "required" ? ", " : ", default ") + t.def + ")";
    }
  });
  return cell(out);
}

/// One row per type of the list: key, description, keys; a type with more than
/// `max_keys_in_cell` keys gets "its N keys, in their own table" (a fields_table the
/// section prints after it).
template <class... Ts>
std::string types_table(const char* key_header, TypeList<Ts...>,
                        std::size_t max_keys_in_cell = static_cast<std::size_t>(-1)) {
  std::string out = std::string("| ") + key_header + " | description | keys |\n|---|---|---|\n";
  auto row = [&]<class P>(std::type_identity<P>) {
    constexpr std::size_t n = std::tuple_size_v<std::decay_t<decltype(Describe<P>::kFields)>>;
    // empty for a type without keys
    const std::string keys = n > max_keys_in_cell
                                 ? "its " + std::to_string(n) + " keys, in their own table"
                                 : keys_cell<P>();
    out += std::string("| `") + Describe<P>::kKey + "` | " + cell(Describe<P>::kDoc) + " |" +
           (keys.empty() ? "" : " " + keys) + " |\n";
  };
  (row(std::type_identity<typename Ts::Params>{}), ...);
  return out;
}

/// One row per field of P: key, unit, allowed, default, meaning.
template <Described P>
std::string fields_table() {
  std::string out = "| key | unit | allowed | default | meaning |\n|---|---|---|---|---|\n";
  for_each_field<P>([&](const auto& f) {
    const FieldText t = field_text<P>(f);
    out += std::string("| `") + f.name + "` | " + cell(t.unit) + " | " + cell(t.allowed) + " | " +
           cell(t.def) + " | " + cell(f.doc) + " |\n";
  });
  return out;
}

/// The dictionary entries of P: its key (a quoted TOML string), its field names and its
/// choices' texts (quoted TOML strings).
template <Described P>
void add_names(std::set<std::string>& out) {
  auto entry = [&](const std::string& word) { out.insert("\"" + word + "\""); };
  if (std::string_view(Describe<P>::kKey) != "")
    entry(std::string("\\\"") + Describe<P>::kKey + "\\\"");
  for_each_field<P>([&](const auto& f) {
    entry(f.name);
    if constexpr (requires { f.choices; })
      for (const auto& c : f.choices) entry(std::string("\\\"") + c.text + "\\\"");
  });
}

template <class... Ts>
void add_names(std::set<std::string>& out, TypeList<Ts...>) {
  (add_names<typename Ts::Params>(out), ...);
}

}  // namespace

std::string schema_dictionary() {
  std::set<std::string> names;
  add_names(names, AllLaws<double>{});
  add_names(names, AllObservers<double>{});
  add_names(names, sim::AllReferences{});
  add_names<SampledParams<double>>(names);
  add_names<ControllerParams<double>>(names);
  add_names(names, sim::AllPlants{});
  add_names<sim::OutputSensorParams>(names);
  add_names<sim::RateSensorParams>(names);
  add_names<sim::ActuatorParams>(names);
  std::string out;
  for (const auto& n : names) out += n + "\n";
  return out;
}

std::string schema_update(const std::string& doc) {
  std::string out = doc;
  for (const auto& s : schema_sections()) {
    const std::string begin = "<!-- adrcsm keys " + s + ": generated, do not edit -->\n";
    const std::string end = "<!-- end adrcsm keys " + s + " -->\n";
    const auto b = out.find(begin);
    if (b == std::string::npos)
      throw std::invalid_argument("no line " + begin.substr(0, begin.size() - 1));
    const auto from = b + begin.size();
    const auto e = out.find(end, from);
    if (e == std::string::npos)
      throw std::invalid_argument("no line " + end.substr(0, end.size() - 1) + " after " +
                                  begin.substr(0, begin.size() - 1));
    out.replace(from, e - from, schema_markdown(s));
  }
  return out;
}

std::vector<std::string> schema_sections() {
  return {"laws",   "observers",  "controller", "reference",
          "plants", "joint-pair", "sensor",     "actuator"};
}

std::string schema_markdown(const std::string& section) {
  if (section == "laws")
    return types_table("type", AllLaws<double>{}) +
           "\nEvery law of a controller also takes its sampled form (`adrcsm/sampled.hpp`, "
           "docs/maths.md, \"Sampled reaching laws\"): `sampled_safe` (true or false, default "
           "false), the cap that keeps one sample from carrying s across the surface of the "
           "loop's nominal one-step map, with `kappa` and `layer` (absent: kappa = 5 c1 and the "
           "layer the reach of the sensors' noise in s, 0 without noise; kappa alone: layer = "
           "inf; the defaults below are the core's, which a scenario's rule replaces); or "
           "`discretization = \"implicit\"`, the backward-Euler step, instead of the cap.\n\n" +
           fields_table<SampledParams<double>>();
  if (section == "observers") return types_table("type", AllObservers<double>{});
  if (section == "controller") return fields_table<ControllerParams<double>>();
  if (section == "reference") return types_table("signal", sim::AllReferences{});
  // The joint pair's 21 keys are the section "joint-pair".
  if (section == "plants") return types_table("model", sim::AllPlants{}, 8);
  if (section == "joint-pair") return fields_table<sim::JointPairParams>();
  if (section == "sensor")
    return "[sensor.y]:\n\n" + fields_table<sim::OutputSensorParams>() + "\n[sensor.y_dot]:\n\n" +
           fields_table<sim::RateSensorParams>();
  if (section == "actuator") return fields_table<sim::ActuatorParams>();
  std::string allowed;
  for (const auto& s : schema_sections()) allowed += (allowed.empty() ? "" : ", ") + s;
  throw std::invalid_argument("unknown section \"" + section + "\"; allowed: " + allowed);
}

}  // namespace adrcsm::scenario
