#include "run/band_text.hpp"

#include <cmath>
#include <cstdio>

#include "adrcsm/reaching_time.hpp"
#include "report/writers.hpp"
#include "scenario/factories.hpp"
#include "scenario/sanity.hpp"
#include "scenario/scenario.hpp"
#include "sim/text.hpp"

namespace adrcsm::run {
namespace {

using sim::printf_text;

/// " (sampled-safe)", " (sampled-safe, kappa = 300)", " (implicit)" or "".
std::string sampled_words(const SampledParams<double>& sampled) {
  const std::string w = report::sampled_words(sampled);
  return w.empty() ? w : " (" + w + ")";
}

/// The band, how it settles, the samples to reach it and the note.
std::string band_lines(const BandRequest& req, const SampledBand<double>& b, double T,
                       const BandOptions& options) {
  std::string out;
  if (std::isfinite(b.band))
    out += printf_text("band:             %.9g (%s)\n", b.band, band_method_key(b.method));
  out += printf_text("settles:          %s", settling_key(b.settling));
  if (b.cycle > 0) out += printf_text(", a cycle of %ld samples", b.cycle);
  out += "\n";
  if (b.samples_to_band >= 0)
    out += printf_text("samples to band:  %ld (%.9g s)\n", b.samples_to_band,
                       static_cast<double>(b.samples_to_band) * T);
  if (const std::string note = band_note(req, b, options); !note.empty())
    out += printf_text("note:             %s\n", note.c_str());
  return out;
}

/// The index of the channel named `name` of the plant, or the error.
std::variant<int, std::string> channel_index(const std::vector<std::string>& channels,
                                             const std::string& name) {
  if (name.empty()) return 0;
  std::string names;
  int channel = -1;
  for (int c = 0; c < static_cast<int>(channels.size()); ++c) {
    if (channels[static_cast<std::size_t>(c)] == name) channel = c;
    names += (names.empty() ? "" : ", ") + channels[static_cast<std::size_t>(c)];
  }
  if (channel >= 0) return channel;
  return "--channel " + name + ": the plant's channels are " +
         (names.empty() ? std::string("one, unnamed") : names);
}

}  // namespace

std::string band_text(const BandRequest& req, const SampledBand<double>& b,
                      const std::optional<NoisyBand>& noisy, const BandOptions& options,
                      const std::string& source) {
  std::string out = source.empty() ? "" : source + "\n";
  const std::string words = sampled_words(req.sampled);
  if (req.c1 > 0.0)
    out += printf_text(
        "law %s%s, zoh map s[k+1] = s[k] - (c1 T)^2/2 e2[k] + T (1 + c1 T/2) (v + d), c1 = %g, "
        "T = %g s, d = %g, s0 = %g, e2(0) = %g\n",
        req.law_key.c_str(), words.c_str(), req.c1, req.sample_time, req.disturbance, req.s0,
        req.e2);
  else
    out +=
        printf_text("law %s%s, euler map s[k+1] = s[k] + T (v + d), T = %g s, d = %g, s0 = %g\n",
                    req.law_key.c_str(), words.c_str(), req.sample_time, req.disturbance, req.s0);
  out += band_lines(req, b, req.sample_time, options);
  if (noisy)
    out += printf_text(
        "with noise:       sd %g on y' (seed %llu): |s| p50 %.4g, p95 %.4g; mean |du| %.4g a "
        "sample (%ld samples after %ld)\n",
        req.noise, static_cast<unsigned long long>(req.seed), noisy->p50, noisy->p95,
        noisy->mean_du, noisy->samples, noisy->warmup);
  return out;
}

std::variant<BandRequest, std::string> scenario_band_request(const ScenarioBandSource& from) {
  const scenario::Scenario sc = scenario::load(from.file);
  if (sc.reaching || sc.controllers.empty())
    return from.file + " is a [reaching] scenario: it has no controller";
  const scenario::ControllerSpec* spec = &sc.controllers.front();
  if (!from.controller.empty()) {
    spec = nullptr;
    std::string names;
    for (const auto& c : sc.controllers) {
      if (c.name == from.controller) spec = &c;
      names += (names.empty() ? "" : ", ") + c.name;
    }
    if (!spec)
      return "--controller " + from.controller + ": not in " + from.file + " (" + names + ")";
  }
  const auto channel = channel_index(sc.channel_names, from.channel);
  if (const auto* err = std::get_if<std::string>(&channel)) return *err;
  const Reference<double> r0 = scenario::make_reference(sc.reference)->at(0.0);
  const sim::ChannelSample m =
      scenario::first_samples(sc).at(static_cast<std::size_t>(std::get<int>(channel)));
  const double e2 = r0.xd_dot - m.x1_dot;
  const double T = sc.simulation.sample_time;
  const double noise = from.noise ? *from.noise
                       : sim::observer_estimates_rate(spec->observer)
                           ? 0.0
                           : sc.instruments.noise(T).y_dot_sd;
  return BandRequest{spec->law,
                     sim::config_key(spec->law),
                     spec->sampled,
                     T,
                     from.disturbance,
                     spec->params.c1 * (r0.xd - m.x1) + e2,
                     spec->params.c1,
                     e2,
                     noise,
                     from.seed};
}

std::string scenario_band_source(const ScenarioBandSource& from) {
  return "scenario " + from.file + ", controller " +
         (from.controller.empty() ? std::string("(the first)") : from.controller) +
         (from.channel.empty() ? "" : ", channel " + from.channel);
}

std::string reaching_text(const ReachingRow& row, const BandRequest& req,
                          const std::optional<SampledBand<double>>& sampled) {
  std::string out = printf_text("law %s from s0 = %g\n", req.law_key.c_str(), req.s0);
  switch (row.kind) {
    case ReachKind::kFinite:
      out += printf_text("closed form:  %.12g s\n", row.analytic);
      break;
    case ReachKind::kAsymptotic:
      out += "closed form:  asymptotic, no finite reaching time\n";
      break;
    case ReachKind::kNoClosedForm:
      out += "closed form:  none for these parameters\n";
      break;
  }
  if (row.numeric)
    out += printf_text("numeric:      %.12g s (Boost.Odeint Dormand-Prince, tolerance 1e-12)\n",
                       *row.numeric);
  else if (row.gave_up_after)
    out += printf_text("numeric:      %s\n", row.refused.c_str());
  else if (!row.refused.empty())
    out += printf_text("numeric:      refused: %s\n", row.refused.c_str());
  else if (row.rounded_to_zero)
    out += printf_text(
        "numeric:      s = 0 not reached (s rounded to 0 at %.12g s; the law is "
        "asymptotic)\n",
        *row.rounded_to_zero);
  else
    out += printf_text("numeric:      s = 0 not reached within %g s\n", row.horizon);
  if (row.disagreement)
    out += printf_text("WARNING:      the numeric time disagrees with the closed form by %.3g %%\n",
                       100.0 * *row.disagreement);
  if (req.law_key == "brl") out += printf_text("Theorem 1 C = %.12f\n", brl_constant());
  if (sampled) {
    out += printf_text("sampled every %g s%s, euler map:\n", req.sample_time,
                       sampled_words(req.sampled).c_str());
    out += band_lines(req, *sampled, req.sample_time, BandOptions{});
  }
  return out;
}

nlohmann::json reaching_json(const ReachingRow& row, const BandRequest& req,
                             const std::optional<SampledBand<double>>& sampled) {
  nlohmann::json j{{"law", req.law_key}, {"s0", req.s0}};
  if (req.law_key == "brl") j["brl_constant"] = brl_constant();  // Theorem 1's, BRL's alone
  j["analytic"] = row.kind == ReachKind::kFinite ? nlohmann::json(row.analytic) : nullptr;
  j["numeric"] = row.numeric ? nlohmann::json(*row.numeric) : nullptr;
  if (row.rounded_to_zero) j["numeric_rounded_to_zero"] = *row.rounded_to_zero;
  if (row.gave_up_after) j["numeric_gave_up_after_steps"] = *row.gave_up_after;
  if (!row.refused.empty()) j["numeric_not_computed"] = row.refused;
  if (row.disagreement) j["numeric_disagreement"] = *row.disagreement;
  j["kind"] = reach_kind_key(row.kind);
  if (sampled) j["sampled"] = band_json(req, *sampled);
  return j;
}

Outcome band_report(const BandRequest& req, long max_samples, bool json,
                    const std::string& source) {
  const BandOptions options{.max_samples = max_samples};
  const auto result = analyse(req, options);
  if (const auto* err = std::get_if<std::string>(&result)) return Outcome::bad_input(*err);
  const auto& b = std::get<SampledBand<double>>(result);
  Outcome out;
  out.warnings = band_warnings(req);
  std::optional<NoisyBand> noisy;
  if (req.noise > 0.0) noisy = noisy_band(req, b);
  if (json) {
    nlohmann::json j = band_json(req, b, options);
    if (noisy) j["noise"] = noisy_json(req, *noisy);
    out.output = j.dump() + '\n';
  } else {
    out.output = band_text(req, b, noisy, options, source);
  }
  return out;
}

Outcome reaching_report(const BandRequest& req, bool sample_time_given, bool json) {
  Outcome out;
  std::optional<SampledBand<double>> sampled;
  if (sample_time_given) {
    const auto result = analyse(req);
    if (const auto* err = std::get_if<std::string>(&result)) return Outcome::bad_input(*err);
    sampled = std::get<SampledBand<double>>(result);
    out.warnings = band_warnings(req);
  }
  // The closed form and the integration; a rounded crossing of an asymptotic law is not a
  // reaching time (reaching_row).
  const ReachingRow row = reaching_row(req.law_key, req.law, req.s0, 100.0);
  out.output =
      json ? reaching_json(row, req, sampled).dump() + '\n' : reaching_text(row, req, sampled);
  return out;
}

Outcome scenario_band_report(const ScenarioBandSource& from, long max_samples, bool json) {
  std::variant<BandRequest, std::string> made = std::string();
  try {
    made = scenario_band_request(from);
  } catch (const scenario::ScenarioError& e) {
    return Outcome::bad_input(e.what(), true);
  }
  if (const auto* err = std::get_if<std::string>(&made)) return Outcome::bad_input(*err);
  return band_report(std::get<BandRequest>(made), max_samples, json, scenario_band_source(from));
}

}  // namespace adrcsm::run
