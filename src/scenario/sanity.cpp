#include "sanity.hpp"

#include "../sim/text.hpp"

namespace adrcsm::scenario {

std::vector<SamplingWarning> sampling_warnings(const Scenario& sc) {
  std::vector<SamplingWarning> out;
  if (sc.reaching || sc.simulation.mode != sim::Mode::kSampled) return out;
  const double T = sc.simulation.sample_time;
  const double duration = sc.simulation.duration;
  if (T >= duration) {
    const long n = sim::sample_count(sc.simulation);
    out.push_back({"simulation.sample_time",
                   sim::six_digits(T) +
                       " s is not below simulation.duration = " + sim::six_digits(duration) +
                       " s: the run has " + std::to_string(n) + " sample" + (n == 1 ? "" : "s")});
  }
  for (const auto& c : sc.controllers) {
    const std::string key = "controller." + c.name;
    const double limit = sim::observer_max_stable_step(c.observer);
    if (T >= limit) {
      const std::string type = sim::config_key(c.observer);
      out.push_back({key + ".observer",
                     "forward Euler " + type +
                         " is unstable at simulation.sample_time = " + sim::six_digits(T) +
                         " s: its step is stable below " + sim::six_digits(limit) +
                         " s (docs/simulation.md); use method = \"zoh\" or a shorter sample time"});
    }
    const double c1T = c.params.c1 * T;
    if (c1T >= 1.0)
      out.push_back({key + ".c1", "c1 * sample_time = " + sim::six_digits(c1T) +
                                      " is not below 1: the surface's time constant 1 / c1 = " +
                                      sim::six_digits(1.0 / c.params.c1) +
                                      " s is shorter than a sample"});
  }
  return out;
}

}  // namespace adrcsm::scenario
