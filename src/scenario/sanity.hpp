// adrcsm scenario files: sampling sanity. A scenario can be valid key by key and still be
// sampled too coarsely for its own gains; these are the checks `check` and `run` print as
// warnings (errors under --strict). docs/simulation.md states each criterion.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scenario.hpp"

namespace adrcsm::scenario {

/// One finding: the key it is about (as --set writes it) and what is wrong, with the numbers.
struct SamplingWarning {
  std::string key;
  std::string text;
};

/// For mode = "sampled" (the criteria are about the discrete-time loop):
/// - simulation.sample_time >= simulation.duration (the run is one sample or none);
/// - each controller's observer at or past its max_stable_step() (forward Euler: RESO and
///   LESO need omega0 T < 2, USDE T / k < 2);
/// - c1 T >= 1 (the surface's time constant 1 / c1 no longer spans a sample);
/// - a law's own condition on the sample time (Gao's law: q T < 1);
/// - a law whose nominal sampled map diverges from the first sample's s (adrcsm/band.hpp);
/// - an actuator lag whose time constant is shorter than the sample time.
/// For mode = "continuous", only a sampled_safe law (it has no effect there). None for a
/// [reaching] scenario.
std::vector<SamplingWarning> sampling_warnings(const Scenario& sc);

/// The first sample of every channel of a closed-loop scenario's plant, the same for every
/// controller: x1 and x1' at t = 0 (the true output's, as the trace's s is).
std::vector<sim::ChannelSample> first_samples(const Scenario& sc);

/// A law whose sample_time_condition() fails at sample time T: its parameter's key ("q")
/// and "q * sample_time = 1 is not below 1: Gao's law needs 1 - q T > 0", the one sentence
/// that `check`, `run` and `band` warn with (the map is still analysed and run as it is);
/// nothing for a law without a condition or one it meets.
std::optional<SamplingWarning> law_sample_time_problem(const sim::LawConfig& law,
                                                       double sample_time);

}  // namespace adrcsm::scenario
