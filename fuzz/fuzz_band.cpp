// libFuzzer harness: the sampled-map analysis, run::analyse (adrcsm/band.hpp) behind
// `adrcsm band`.
//
// The input is lines KEY=VALUE: law (a law's key; "brl" by default), safe (1: the sampled-
// safe cap), implicit (1: the implicit step), kappa, layer, c1 (> 0: the zoh map), e2,
// sample_time, disturbance, s0 (numbers read by strtod), and any other key a field of the
// law, given as text as the command's flags give it. The request is checked as the command
// checks it; a valid one is analysed with a budget of 1e4 samples and must keep the analysis'
// promises: a settled result has a finite band >= 0, the evaluation count is not negative,
// and a sampled-safe or implicit nominal Euler map never carries s across the surface in one
// sample (so it cannot cycle, wander or diverge). A broken promise aborts; so does a crash, a
// hang or a sanitizer report: each is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "fuzz_support.hpp"
#include "run/band.hpp"
#include "run/law_options.hpp"

namespace {

double number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end == text.c_str() ? 0.0 : v;
}

[[noreturn]] void broken(const char* promise) {
  std::fprintf(stderr, "fuzz_band: broken promise: %s\n", promise);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string law = "brl";
  std::map<std::string, std::string> fields;
  adrcsm::run::BandRequest req;
  for (const std::string& line : adrcsm_fuzz::lines(adrcsm_fuzz::as_text(data, size))) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    if (key == "law") {
      law = value;
    } else if (key == "safe") {
      req.sampled.safe = value == "1";
    } else if (key == "implicit") {
      if (value == "1") req.sampled.discretization = adrcsm::LawDiscretization::kImplicit;
    } else if (key == "kappa") {
      req.sampled.kappa = number(value);
    } else if (key == "layer") {
      req.sampled.layer = number(value);
    } else if (key == "c1") {
      req.c1 = number(value);
    } else if (key == "e2") {
      req.e2 = number(value);
    } else if (key == "sample_time") {
      req.sample_time = number(value);
    } else if (key == "disturbance") {
      req.disturbance = number(value);
    } else if (key == "s0") {
      req.s0 = number(value);
    } else {
      fields[key] = value;
    }
  }
  auto made = adrcsm::run::law_from_values(law, fields);
  if (!std::holds_alternative<adrcsm::sim::LawConfig>(made)) return 0;
  req.law = std::get<adrcsm::sim::LawConfig>(made);
  req.law_key = law;
  const adrcsm::BandOptions options{.max_samples = 10000};
  const auto result = adrcsm::run::analyse(req, options);
  if (!std::holds_alternative<adrcsm::SampledBand<double>>(result)) return 0;
  const auto& b = std::get<adrcsm::SampledBand<double>>(result);
  using adrcsm::Settling;
  const bool settled = b.settling == Settling::kSurface || b.settling == Settling::kPoint ||
                       b.settling == Settling::kCycle || b.settling == Settling::kBounded;
  if (settled && !(std::isfinite(b.band) && b.band >= 0.0))
    broken("a settled band is finite, >= 0");
  if (b.samples < 0) broken("the evaluation count is not negative");
  if (b.settling == Settling::kCycle && b.cycle < 2) broken("a cycle has two samples or more");
  // The safe and the implicit nominal Euler maps never change the sign of s and never grow
  // |s|: they cannot cycle, wander or diverge. (On the zoh map the drift of e2 may carry s
  // across while e2 decays.)
  if (req.sampled.active() && req.c1 == 0.0 && req.disturbance == 0.0 &&
      (b.settling == Settling::kCycle || b.settling == Settling::kBounded ||
       b.settling == Settling::kDiverged))
    broken("the sampled-safe nominal map never crosses the surface");
  (void)adrcsm::run::band_json(req, b, options).dump();
  return 0;
}
