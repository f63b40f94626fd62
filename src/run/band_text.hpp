// adrcsm runner: what `band` and `reaching-time` print, as text and JSON, and the band
// request a scenario's controller makes; the command prints these, Python may too.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>

#include "run/band.hpp"
#include "run/outcome.hpp"
#include "run/run.hpp"

namespace adrcsm::run {

/// The band analysis in words: the map's line (law, sampled form, map, T, d, s0, and c1 and
/// e2 on the zoh map) after `source` when it is not empty, then the band, how it settles,
/// the samples to reach it, the note, and the noisy orbit's quantiles where there are some.
std::string band_text(const BandRequest& request, const SampledBand<double>& band,
                      const std::optional<NoisyBand>& noisy, const BandOptions& options,
                      const std::string& source);

/// Where a scenario's band request comes from: the file, the controller (empty: the first)
/// and the channel (empty: the first).
struct ScenarioBandSource {
  std::string file, controller, channel;
  std::optional<double> noise;  ///< the sd on y' to use; none: the scenario's rate sensor's
  std::uint64_t seed = 1;
  double disturbance = 0.0;
};

/// The request a scenario's controller makes: its law and sampled form (the rule resolved),
/// c1, the sample time, s and e2 at the first sample of the channel, the rate sensor's noise
/// sd where none is given (0 for an observer that estimates the rate); or the error naming
/// the controller or channel that is not there. Throws scenario::ScenarioError for a file
/// that does not load.
std::variant<BandRequest, std::string> scenario_band_request(const ScenarioBandSource& from);

/// "scenario FILE, controller NAME[, channel NAME]": band_text's source line.
std::string scenario_band_source(const ScenarioBandSource& from);

/// reaching-time's answer: the closed form and the numeric time (row), Theorem 1's C for BRL
/// alone, and the sampled band where one was analysed (at request.sample_time).
std::string reaching_text(const ReachingRow& row, const BandRequest& request,
                          const std::optional<SampledBand<double>>& sampled);
nlohmann::json reaching_json(const ReachingRow& row, const BandRequest& request,
                             const std::optional<SampledBand<double>>& sampled);

/// `adrcsm band` of a checked request: the band (and the noisy orbit where request.noise > 0),
/// as text after the line `source` (when not empty) or as JSON, with the request's warnings;
/// bad input where the analysis refuses the request.
Outcome band_report(const BandRequest& request, long max_samples, bool json,
                    const std::string& source);

/// `adrcsm reaching-time` of a law: the closed form and the integration from s0, and, where a
/// sample time is given, the band of the sampled map (request.sampled at request.sample_time)
/// with its warnings; as text or JSON. Bad input where the sampled analysis refuses the
/// request. The caller checks s0 (0 or normal) and that a sampled form that acts over a sample
/// has its sample time.
Outcome reaching_report(const BandRequest& request, bool sample_time_given, bool json);

/// `adrcsm band SCENARIO`: the request the scenario's controller makes (scenario_band_request),
/// reported as band_report does; bad input (naming the file) where the scenario does not load.
Outcome scenario_band_report(const ScenarioBandSource& from, long max_samples, bool json);

}  // namespace adrcsm::run
