#include "band.hpp"

#include <cmath>

#include "scenario/reader.hpp"

namespace adrcsm::run {
namespace {

std::string outside(const char* flag, double v, Domain d) {
  return std::string(flag) + " = " + scenario::number_text(v) + " is outside the allowed range " +
         domain_text(d);
}

// The law as published: no cap, no implicit step.
bool as_published(const BandRequest& r) {
  return !r.sampled.safe && r.sampled.discretization == LawDiscretization::kExplicit;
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
  if (const ParamError e = r.sampled.validate())
    return "--" + std::string(e.name) + " = " + scenario::number_text(e.value) +
           " is outside the allowed range " + e.allowed;
  if (const auto* gao = std::get_if<GaoParams<double>>(&r.law)) {
    const double qT = gao->q * r.sample_time;
    if (!(qT < 1.0))
      return "--q = " + scenario::number_text(gao->q) +
             ": Gao's law needs 1 - q T > 0, and q T = " + scenario::number_text(qT) +
             " at --sample-time = " + scenario::number_text(r.sample_time);
  }
  return sim::sampled_band(r.law, r.sampled, {r.sample_time, r.c1, r.e2}, r.disturbance, r.s0,
                           options);
}

std::string band_note(const BandRequest& r, const SampledBand<double>& b, const BandOptions& o) {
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
  if (const auto* crl = std::get_if<CrlParams<double>>(&r.law);
      crl && as_published(r) && r.c1 == 0.0 && r.disturbance == 0.0 &&
      b.settling == Settling::kCycle) {
    const double step = crl->epsilon * r.sample_time;
    return "CRL's 2-cycle depends on the phase at which s arrives: its band lies between eps T / 2 "
           "= " +
           scenario::number_text(step / 2) + " and eps T = " + scenario::number_text(step) +
           "; this s0 gives the value above";
  }
  if (std::holds_alternative<GaoParams<double>>(r.law) && as_published(r) && r.c1 == 0.0 &&
      b.settling == Settling::kCycle)
    return "samples_to_band is the first sample inside the band; the orbit approaches the cycle "
           "by a factor (1 - q T)^2 every two samples";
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
  if (const std::string note = band_note(r, b, o); !note.empty()) j["note"] = note;
  return j;
}

}  // namespace adrcsm::run
