#include "sanity.hpp"

#include <cmath>

#include "../sim/text.hpp"
#include "factories.hpp"

namespace adrcsm::scenario {

std::vector<sim::ChannelSample> first_samples(const Scenario& sc) {
  std::vector<sim::ChannelSample> first;
  // The plant a run integrates, and the true output with the output disturbance.
  auto plant = make_plant(sc);
  const auto io = make_instruments(sc, *plant);
  const std::vector<double> x = plant->initial_state();
  const std::vector<double> u0(static_cast<std::size_t>(plant->channels()), 0.0);
  for (int ch = 0; ch < plant->channels(); ++ch) {
    first.push_back(plant->sample(ch, 0.0, x, u0));
    if (io) io->measure(ch, 0.0, first.back());
  }
  return first;
}

std::optional<SamplingWarning> law_sample_time_problem(const sim::LawConfig& law, double T) {
  const SampleTimeCondition<double> c = sim::law_sample_time_condition(law, T);
  if (!c.violated()) return std::nullopt;
  return SamplingWarning{c.param, std::string(c.param) + " * sample_time = " +
                                      sim::six_digits(c.value) + " is not below 1: " + c.why};
}

std::vector<SamplingWarning> sampling_warnings(const Scenario& sc) {
  std::vector<SamplingWarning> out;
  if (sc.reaching) return out;
  if (sc.simulation.mode != sim::Mode::kSampled) {
    for (const auto& c : sc.controllers)
      if (c.sampled.active())
        out.push_back({"controller." + c.name + ".law." +
                           (c.sampled.safe ? "sampled_safe" : "discretization"),
                       "has no effect with simulation.mode = \"continuous\": the sampled form "
                       "acts over a held sample, and a continuous-time law is the law itself"});
    return out;
  }
  const double T = sc.simulation.sample_time;
  const double duration = sc.simulation.duration;
  if (T >= duration) {
    const long n = sim::sample_count(sc.simulation);
    out.push_back({"simulation.sample_time",
                   sim::six_digits(T) +
                       " s is not below simulation.duration = " + sim::six_digits(duration) +
                       " s: the run has " + std::to_string(n) + " sample" + (n == 1 ? "" : "s")});
  }
  if (const double tau = sc.instruments.actuator.time_constant; tau > 0 && tau < T)
    out.push_back({"actuator.time_constant",
                   sim::six_digits(tau) +
                       " s is shorter than simulation.sample_time = " + sim::six_digits(T) +
                       " s: the lag settles within one sample, so it hardly shapes the held "
                       "command; is this the time constant meant?"});
  const Reference<double> r0 = make_reference(sc.reference)->at(0.0);
  const std::vector<sim::ChannelSample> first = first_samples(sc);
  for (const auto& c : sc.controllers) {
    const std::string key = "controller." + c.name;
    if (const auto problem = law_sample_time_problem(c.law, T))
      out.push_back({key + ".law." + problem->key, problem->text});
    // The loop's nominal one-step map from the first sample's s and e2 (docs/maths.md, "The
    // loop's one-step map").
    for (const sim::ChannelSample& m : first) {
      const double e2 = r0.xd_dot - m.x1_dot;
      const double s0 = c.params.c1 * (r0.xd - m.x1) + e2;
      if (!std::isfinite(s0)) continue;
      const auto band = sim::sampled_band(c.law, c.sampled, {T, c.params.c1, e2}, 0.0, s0,
                                          {.max_samples = 1000000});
      if (band.settling == Settling::kDiverged)
        out.push_back(
            {key + ".law",
             "the loop's sampled map of s (zero-order hold, c1 = " + sim::six_digits(c.params.c1) +
                 ") from s0 = " + sim::six_digits(s0) +
                 " diverges at sample_time = " + sim::six_digits(T) +
                 " s (each sample overshoots the surface by more than it started); set "
                 "sampled_safe = true in the law or shorten the sample time (`adrcsm band`)"});
    }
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
