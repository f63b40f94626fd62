// adrcsm scenario files: the plant, reference and controllers a validated scenario names.
#pragma once

#include <memory>
#include <vector>

#include "scenario.hpp"

namespace adrcsm::scenario {

std::unique_ptr<sim::Plant> make_plant(const PlantSpec& spec);
std::unique_ptr<sim::ReferenceSignal> make_reference(const ReferenceSpec& spec);

/// One controller per channel of plant, as spec says: b0 per channel when given, the
/// plant's nominal b of each channel when spec.b0_from_plant. Throws std::invalid_argument
/// with the core's message on a bad parameter.
std::vector<std::unique_ptr<sim::AnyController>> make_controllers(const ControllerSpec& spec,
                                                                  const sim::Plant& plant);

}  // namespace adrcsm::scenario
