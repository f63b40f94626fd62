// adrcsm runner: the sampled-data analysis of a reaching law (adrcsm band, and the sampled
// part of adrcsm reaching-time), checked and as JSON.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "sim/any_controller.hpp"

namespace adrcsm::run {

struct BandRequest {
  sim::LawConfig law;
  std::string law_key;            ///< as given: "brl"
  SampledParams<double> sampled;  ///< the law's sampled form: cap (and kappa) or implicit
  double sample_time = 1e-3;      ///< T [s], (0, inf)
  double disturbance = 0.0;       ///< constant d added to s' [unit of s per s], finite
  double s0 = 6.0;                ///< initial sliding variable, 0 or normal
  /// The map: 0 is the Euler map s[k+1] = s[k] + T (v + d); c1 > 0 the loop's zero-order-hold
  /// map of s and e2 with this surface slope [1/s] (adrcsm/sampled.hpp, HeldSample).
  double c1 = 0.0;
  double e2 = 0.0;         ///< e2 at the first sample (the zoh map), finite
  double noise = 0.0;      ///< sd of Gaussian noise on the measured y' [unit of s], [0, inf)
  std::uint64_t seed = 1;  ///< of that noise
};

/// |s| once settled with Gaussian noise of sd `noise` on the measured y' (so on the measured
/// s and e2 alike, and on the command's c1 e2 part): quantiles of |s| and the command's
/// mean change per sample, u = (c1 e2_m + xd'' + e3 - v) / b0 with b0 = b = 1.
struct NoisyBand {
  double p50 = 0.0, p95 = 0.0;  ///< of |s| over the measured samples
  double mean_du = 0.0;         ///< mean |u[k+1] - u[k]| [unit of s per s]
  long warmup = 0;              ///< samples run before measuring
  long samples = 0;             ///< samples measured
};

/// Iterates the request's map with measurement noise (request.noise > 0, seeded): warm-up
/// of the deterministic samples_to_band (when found) plus 10 / (c1 T) samples (the e2 mode's
/// decay; none for the Euler map), at most kMaxNoisyWarmup in all, then kNoisySamples samples
/// measured. Where the deterministic map diverged, or the noisy orbit does, the quantiles and
/// mean_du are NaN and samples counts what was measured.
inline constexpr long kNoisySamples = 100000;
inline constexpr long kMaxNoisyWarmup = 10000000;
NoisyBand noisy_band(const BandRequest& request, const SampledBand<double>& deterministic);

/// The analysis of a valid request, or the error naming the flag and its allowed range
/// ("--sample-time = 0 is outside the allowed range (0, inf)").
std::variant<SampledBand<double>, std::string> analyse(const BandRequest& request,
                                                       const BandOptions& options = {});

/// What `check` would warn about in the request (Gao's law with q T >= 1), one sentence each;
/// the map is analysed as it is.
std::vector<std::string> band_warnings(const BandRequest& request);

/// What the result means where a number alone would mislead ("" otherwise): why it did not
/// settle, CRL's phase-dependent band, how Gao's orbit approaches its cycle.
std::string band_note(const BandRequest& request, const SampledBand<double>& band,
                      const BandOptions& options = {});

/// "euler" (c1 = 0) or "zoh".
const char* band_model_key(const BandRequest& request);

/// One JSON object: "law", "sampled_safe" (and "kappa", "layer", "discretization" where
/// set), "model", "c1" and "e2" (zoh), "sample_time", "disturbance", "s0", "band",
/// "cycle" (samples, or null), "samples_to_band" (or null), "method", "settling",
/// "tolerance", "evaluations", "knife_edge", "warnings" (band_warnings) where there are any,
/// and "note" (band_note) where there is one.
nlohmann::json band_json(const BandRequest& request, const SampledBand<double>& band,
                         const BandOptions& options = {});
/// "noise": {"sd", "seed", "p50", "p95", "mean_du", "warmup", "samples"}.
nlohmann::json noisy_json(const BandRequest& request, const NoisyBand& noisy);

}  // namespace adrcsm::run
