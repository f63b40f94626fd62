#include "law_options.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>

#include "scenario/reader.hpp"

namespace adrcsm::run {
namespace {

// The whole text as a double, or none.
std::optional<double> parse_double(const std::string& text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end) return std::nullopt;
  return v;
}

template <class P>
std::variant<sim::LawConfig, std::string> build(const std::map<std::string, std::string>& given) {
  P p{};
  std::set<std::string> used;
  std::string error;
  for_each_field<P>([&](const auto& f) {
    const auto it = given.find(f.name);
    if (it == given.end() || !error.empty()) return;
    used.insert(f.name);
    if constexpr (kIsNumberField<std::decay_t<decltype(f)>>) {
      const auto v = parse_double(it->second);
      // 1e400, and 1e-400 (which would read as 0), are numbers out of range.
      if (const std::string range = scenario::range_problem(it->second); !v && !range.empty())
        error = "--" + it->first + " = " + it->second + range;
      else if (!v)
        error = "--" + it->first + " = " + it->second + " is not a number";
      else
        p.*(f.member) = *v;
    } else {
      const auto* c = f.find(it->second);
      std::vector<std::string> texts;
      for (const auto& ch : f.choices) texts.emplace_back(ch.text);
      if (!c)
        error = "--" + it->first + " = " + it->second + " is not one of " + scenario::join(texts);
      else
        p.*(f.member) = c->value;
    }
  });
  if (!error.empty()) return error;
  for (const auto& [name, text] : given) {
    if (used.count(name)) continue;
    std::vector<std::string> own;
    for_each_field<P>([&](const auto& f) { own.push_back(std::string("--") + f.name); });
    return "--" + name + " does not apply to " + Describe<P>::kKey +
           " (its parameters: " + scenario::join(own) + ")";
  }
  if (const ParamError e = p.validate()) {
    return std::string("--") + e.name + " = " + scenario::number_text(e.value) +
           " is outside the allowed range " + e.allowed + " for " + e.owner;
  }
  return sim::LawConfig(p);
}

template <class... L>
void collect_options(TypeList<L...>, std::map<std::string, std::string>& help) {
  (for_each_field<typename L::Params>([&](const auto& f) {
     std::string& h = help[f.name];
     h += std::string(h.empty() ? "" : "; ") + Describe<typename L::Params>::kOwner + ": " + f.doc;
     if constexpr (kIsNumberField<std::decay_t<decltype(f)>>)
       h += std::string(", ") + domain_text(f.domain);
   }),
   ...);
}

}  // namespace

std::vector<std::string> law_keys() { return scenario::keys_of(AllLaws<double>{}); }

std::vector<LawOption> law_options() {
  std::map<std::string, std::string> help;
  collect_options(AllLaws<double>{}, help);
  std::vector<LawOption> out;
  for (auto& [name, h] : help) out.push_back({name, h});
  return out;
}

std::variant<sim::LawConfig, std::string> law_from_values(
    const std::string& key, const std::map<std::string, std::string>& given) {
  std::optional<std::variant<sim::LawConfig, std::string>> out;
  with_key(key, AllLaws<double>{},
           [&]<class L>(std::type_identity<L>) { out = build<typename L::Params>(given); });
  if (!out) return "--law " + key + " is not one of " + scenario::join(law_keys());
  return *out;
}

}  // namespace adrcsm::run
