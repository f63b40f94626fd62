// adrcsm scenario files: the plant, reference and controllers a validated scenario names.
#pragma once

#include <memory>
#include <vector>

#include "scenario.hpp"

namespace adrcsm::scenario {

/// The bare plant of the [plant] table: sim::make_plant(const PlantSpec&).
using sim::make_plant;
/// The plant a run integrates: the bare plant, wrapped in an ActuatedPlant when the scenario
/// has an actuator lag or an input disturbance.
std::unique_ptr<sim::Plant> make_plant(const Scenario& sc);
/// The sample-time parts of the layer for a run on `plant` (sensors, the actuator's rate
/// limit, dead zone and delay, the output disturbance), seeded with sc.simulation.seed;
/// nullptr when the scenario has none, so that the loop runs as on the bare plant.
std::unique_ptr<sim::Instruments> make_instruments(const Scenario& sc, const sim::Plant& plant);
std::unique_ptr<sim::ReferenceSignal> make_reference(const ReferenceSpec& spec);

/// The b0 channel c's controller uses: the plant's nominal b of the channel when
/// spec.b0_from_plant, else the channel's entry of spec.b0_per_channel, else spec.params.b0.
double channel_b0(const ControllerSpec& spec, const sim::Plant& plant, int c);

/// One controller per channel of plant, as spec says: b0 per channel when given, the
/// plant's nominal b of each channel when spec.b0_from_plant. Throws std::invalid_argument
/// with the core's message on a bad parameter.
std::vector<std::unique_ptr<sim::AnyController>> make_controllers(const ControllerSpec& spec,
                                                                  const sim::Plant& plant);

}  // namespace adrcsm::scenario
