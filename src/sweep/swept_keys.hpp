// The keys a sweep or a tune varies: checks that each is a key a run reads, and which
// controller it belongs to. adrcsm sweep (--grid, --vary) and adrcsm tune (--free, --vary)
// share them, so both refuse the same keys with the same words.
#pragma once

#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace adrcsm::sweep {

/// The controller whose key `key` is (controller.NAME.KEY or controller[N].KEY, as --set
/// names them), "" for a key of no controller.
std::string controller_of(const std::string& key,
                          const std::vector<scenario::ControllerSpec>& controllers);

/// What is wrong with varying `key` on `file` loaded with `sets` (nominal: that load), or
/// "" when nothing is: a [paper] key (no run reads it), a [plant.parameters] name the
/// expression plant does not have (with the nearest one), a key the schema does not know
/// (the loader's error, with its suggestion), or a key --set gives as well. `probe` is a
/// value the key is loaded with to ask the schema; its range is not judged here.
std::string swept_key_problem(const scenario::ScenarioFile& file, const scenario::Scenario& nominal,
                              const std::vector<std::string>& sets, const std::string& key,
                              double probe);

}  // namespace adrcsm::sweep
