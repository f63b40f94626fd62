#include "band.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "scenario/reader.hpp"
#include "scenario/sanity.hpp"
#include "sim/random.hpp"

namespace adrcsm::run {
namespace {

std::string outside(const char* flag, double v, Domain d) {
  return std::string(flag) + " = " + scenario::number_text(v) + " is outside the allowed range " +
         domain_text(d);
}

}  // namespace

const char* band_model_key(const BandRequest& r) { return r.c1 > 0.0 ? "zoh" : "euler"; }

std::variant<SampledBand<double>, std::string> analyse(const BandRequest& r,
                                                       const BandOptions& options) {
  if (!in_domain(r.sample_time, Domain::kPositive))
    return outside("--sample-time", r.sample_time, Domain::kPositive);
  if (!in_domain(r.disturbance, Domain::kFinite))
    return outside("--disturbance", r.disturbance, Domain::kFinite);
  if (!in_domain(r.s0, Domain::kZeroOrNormal)) return outside("--s0", r.s0, Domain::kZeroOrNormal);
  if (!(r.c1 == 0.0 || in_domain(r.c1, Domain::kPositive)))
    return outside("--c1", r.c1, Domain::kPositive);
  if (!in_domain(r.e2, Domain::kFinite)) return outside("--e2", r.e2, Domain::kFinite);
  if (!in_domain(r.noise, Domain::kNonNegative))
    return outside("--noise", r.noise, Domain::kNonNegative);
  if (const ParamError e = r.sampled.validate())
    return "--" + std::string(e.name) + " = " + scenario::number_text(e.value) +
           " is outside the allowed range " + e.allowed;
  return sim::sampled_band(r.law, r.sampled, {r.sample_time, r.c1, r.e2}, r.disturbance, r.s0,
                           options);
}

std::vector<std::string> band_warnings(const BandRequest& r) {
  std::vector<std::string> out;
  if (auto problem = scenario::law_sample_time_problem(r.law, r.sample_time))
    out.push_back(std::move(problem->text));
  return out;
}

std::string band_note(const BandRequest& r, const SampledBand<double>& b, const BandOptions& o) {
  if (b.knife_edge)
    return "a knife edge: from exactly this s0 the map lands on s = 0, from s0 (1 +- " +
           scenario::number_text(kKnifeEdge<double>) +
           ") it does not; the band, cycle and samples to band are those of the nudged orbit";
  switch (b.settling) {
    case Settling::kNotSettled:
      return "no value repeated within " +
             scenario::number_text(static_cast<double>(o.max_samples)) +
             " samples and the orbit did not recur in the last quarter of them: the law may not "
             "dominate the disturbance (|d| >= its rate near the surface), or it converges too "
             "slowly for the budget";
    case Settling::kStalled:
      return "the step T |law(s) + d| is below the resolution of s: s stops without being at rest";
    case Settling::kDiverged:
      return "|s| overflowed: each sample overshoots the surface by more than s started with; the "
             "sampled-safe law cannot overshoot";
    case Settling::kBounded:
      return "no value repeated within the budget: the band is the largest |s| of its last "
             "quarter";
    default:
      break;
  }
  if (!r.sampled.active() && r.c1 == 0.0 && b.settling == Settling::kCycle) {
    const EulerCycleNote<double> note =
        sim::law_euler_cycle_note(r.law, r.sample_time, r.disturbance);
    if (note.text) {
      std::string out = note.text;
      for (const auto& [mark, value] :
           {std::pair{"{low}", note.low}, std::pair{"{high}", note.high}})
        if (const auto at = out.find(mark); at != std::string::npos)
          out.replace(at, std::string(mark).size(), scenario::number_text(value));
      return out;
    }
  }
  return "";
}

nlohmann::json band_json(const BandRequest& r, const SampledBand<double>& b, const BandOptions& o) {
  auto number_or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; };
  nlohmann::json j{{"law", r.law_key},
                   {"sampled_safe", r.sampled.safe},
                   {"model", band_model_key(r)},
                   {"sample_time", r.sample_time},
                   {"disturbance", r.disturbance},
                   {"s0", r.s0}};
  if (r.sampled.safe && std::isfinite(r.sampled.kappa)) j["kappa"] = r.sampled.kappa;
  if (r.sampled.safe && std::isfinite(r.sampled.layer)) j["layer"] = r.sampled.layer;
  if (r.sampled.discretization == LawDiscretization::kImplicit) j["discretization"] = "implicit";
  if (r.c1 > 0.0) {
    j["c1"] = r.c1;
    j["e2"] = r.e2;
  }
  j["band"] = number_or_null(b.band);
  j["cycle"] = b.cycle > 0 ? nlohmann::json(b.cycle) : nullptr;
  j["samples_to_band"] = b.samples_to_band >= 0 ? nlohmann::json(b.samples_to_band) : nullptr;
  j["method"] = band_method_key(b.method);
  j["settling"] = settling_key(b.settling);
  j["tolerance"] = b.tolerance;
  j["evaluations"] = b.samples;
  j["knife_edge"] = b.knife_edge;
  if (const auto w = band_warnings(r); !w.empty()) j["warnings"] = w;
  if (const std::string note = band_note(r, b, o); !note.empty()) j["note"] = note;
  return j;
}

NoisyBand noisy_band(const BandRequest& r, const SampledBand<double>& deterministic) {
  NoisyBand out;
  const double T = r.sample_time, c1 = r.c1, d = r.disturbance;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // e2's mode decays as (1 - c1 T)^k: 10 / (c1 T) samples, at most kMaxNoisyWarmup.
  const double decay = c1 > 0.0 ? std::ceil(10.0 / (c1 * T)) : 0.0;
  out.warmup = std::max(deterministic.samples_to_band, 0L) +
               static_cast<long>(std::min(decay, static_cast<double>(kMaxNoisyWarmup)));
  out.warmup = std::min(out.warmup, kMaxNoisyWarmup);
  out.samples = kNoisySamples;
  if (deterministic.settling == Settling::kDiverged) {
    out.p50 = out.p95 = out.mean_du = nan;
    out.samples = 0;
    return out;
  }
  sim::SplitMix64 rng = sim::stream_for(r.seed, 0);
  std::vector<double> seen;
  seen.reserve(static_cast<std::size_t>(out.samples));
  double sum_du = 0.0, last_u = 0.0;
  std::visit(
      [&](const auto& p) {
        using Law = sim::LawFor<decltype(p)>;
        const SampledSafe<Law> law(Law(p), r.sampled);
        // True s and e2; the controller sees both with the same noise n (s = c1 e1 + e2, and
        // the noise is on y'). Over the sample e2' = v + d - c1 (e2 + n), which is the held
        // map's with s' = v + d - c1 n.
        double s = r.s0, e2 = r.e2;
        for (long k = 0; k < out.warmup + out.samples; ++k) {
          const double n = r.noise * rng.normal();
          const double v = law.sampled(s + n, HeldSample<double>{T, c1, e2 + n});
          const double u = c1 * (e2 + n) - v;
          // The true map, with the held command's c1 e2 part off by c1 n: s' = v + d - c1 n.
          const HeldSample<double> h{T, c1, e2};
          const double w = v + d - c1 * n;
          s = h.next_s(s, w);
          e2 = h.next_e2(w);
          if (!std::isfinite(s) || !std::isfinite(e2)) break;  // diverged under the noise
          if (k >= out.warmup) {
            seen.push_back(std::abs(s));
            if (k > out.warmup) sum_du += std::abs(u - last_u);
          }
          last_u = u;
        }
      },
      r.law);
  if (seen.size() < static_cast<std::size_t>(out.samples)) {
    out.p50 = out.p95 = out.mean_du = nan;  // the noisy orbit diverged
    out.samples = static_cast<long>(seen.size());
    return out;
  }
  auto quantile = [&](double q) {
    const auto i = static_cast<std::size_t>(q * static_cast<double>(seen.size() - 1));
    std::nth_element(seen.begin(), seen.begin() + static_cast<std::ptrdiff_t>(i), seen.end());
    return seen[i];
  };
  out.p50 = quantile(0.5);
  out.p95 = quantile(0.95);
  out.mean_du = sum_du / static_cast<double>(out.samples - 1);
  return out;
}

nlohmann::json noisy_json(const BandRequest& r, const NoisyBand& n) {
  auto number_or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; };
  return {{"sd", r.noise},
          {"seed", r.seed},
          {"p50", number_or_null(n.p50)},
          {"p95", number_or_null(n.p95)},
          {"mean_du", number_or_null(n.mean_du)},
          {"warmup", n.warmup},
          {"samples", n.samples}};
}

}  // namespace adrcsm::run
