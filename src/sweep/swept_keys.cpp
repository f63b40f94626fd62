#include "sweep/swept_keys.hpp"

#include <fmt/format.h>

#include <string_view>
#include <variant>

#include "scenario/overrides.hpp"
#include "scenario/reader.hpp"

namespace adrcsm::sweep {

std::string controller_of(const std::string& key,
                          const std::vector<scenario::ControllerSpec>& controllers) {
  constexpr std::string_view kByName = "controller.", kByIndex = "controller[";
  if (key.starts_with(kByName)) {
    const std::string rest = key.substr(kByName.size());
    return rest.substr(0, rest.find('.'));
  }
  if (key.starts_with(kByIndex)) {
    const std::size_t close = key.find(']');
    std::size_t index = 0;
    try {
      index = std::stoul(key.substr(kByIndex.size(), close - kByIndex.size()));
    } catch (const std::exception&) {
      return "";
    }
    return index < controllers.size() ? controllers[index].name : "";
  }
  return "";
}

std::string swept_key_problem(const scenario::ScenarioFile& file, const scenario::Scenario& nominal,
                              const std::vector<std::string>& sets, const std::string& key,
                              double probe) {
  if (key.rfind("paper.", 0) == 0)
    return key + ": the [paper] values are the paper's, shown beside ours; no run reads them";
  constexpr std::string_view kParameters = "plant.parameters.";
  if (key.rfind(kParameters, 0) == 0) {
    // [plant.parameters] takes any name, so a misspelt one would be a new parameter no
    // expression uses.
    const std::string name = key.substr(kParameters.size());
    std::vector<std::string> names;
    for (const auto& [n, value] : nominal.plant_parameters) names.push_back(n);
    if (!nominal.plant_parameters.count(name)) {
      std::string problem = key + ": the scenario has no parameter \"" + name + "\"";
      if (const auto s = scenario::Reader::suggest(name, names); !s.empty())
        problem += " (did you mean \"" + s + "\"?)";
      return problem + "; its [plant.parameters]: " +
             (names.empty() ? std::string("none") : scenario::join(names));
    }
  }
  // A key the schema does not know is refused whatever its value.
  std::vector<std::string> with_key = sets;
  with_key.push_back(key + "=" + fmt::format("{}", probe));
  try {
    file.load(with_key);
  } catch (const scenario::ScenarioError& e) {
    if (!e.unknown_keys.empty()) return e.what();
    if (std::string(e.what()).find(scenario::kSetAlready) != std::string::npos)
      return key + " is given by --set as well; a swept key takes the sweep's values";
  }
  return "";
}

}  // namespace adrcsm::sweep
