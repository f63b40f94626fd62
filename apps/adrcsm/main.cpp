// adrcsm: simulate ADRC-SM controllers on scenario files and reproduce the paper.
//
//   adrcsm run SCENARIO [-o DIR] [--set key=value ...] [--no-figures] [--decimate N] [--strict]
//   adrcsm check SCENARIO [--set key=value ...] [--strict]
//   adrcsm reaching-time --law brl --epsilon 5 --a 0.5 --s0 6 [--sampled-safe --sample-time T]
//                [--json]
//   adrcsm band --law brl --epsilon 100 --a 0.5 --sample-time 0.001 [--disturbance D]
//                [--s0 S] [--sampled-safe] [--json]
//   adrcsm reproduce [-o DIR] [--scenarios DIR]
//   adrcsm sweep SCENARIO --grid KEY=START:STOP:COUNT ... [--samples N --vary KEY=uniform(A,B)
//                [--seed S]] [--jobs J] [-o DIR] [--metric NAME[,NAME]] [--controllers NAME]
//                [--log] [--trace-run K]
//   adrcsm tune SCENARIO --free KEY=LO:HI ... --objective EXPR [--constraint EXPR ...]
//                [--controller NAME] [--vary KEY=DIST ... --samples N [--statistic p95]]
//                [--budget N] [--seed S] [--jobs J] [-o DIR]
//   adrcsm keys [laws | observers | controller | reference | joint-pair | sensor | actuator]
//                the scenario key tables of docs/scenarios.md, from the descriptors
// Exit codes: 0 done, 1 a run stopped early or an output failed, 2 bad input.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "report/mat.hpp"
#include "report/output_dir.hpp"
#include "report/writers.hpp"
#include "run/band.hpp"
#include "run/law_options.hpp"
#include "run/run.hpp"
#include "scenario/reader.hpp"
#include "scenario/sanity.hpp"
#include "scenario/schema_docs.hpp"
#include "sweep/parallel.hpp"
#include "sweep/sweep.hpp"
#include "tune/tune.hpp"

#ifndef ADRCSM_SCENARIO_DIR
#define ADRCSM_SCENARIO_DIR "scenarios/paper"
#endif

namespace {

using namespace adrcsm;

// The numeric flags (--s0, --sample-time, --disturbance): CLI11 reads a long double and
// narrows it, so 1e-400 became 0 without a word. A number out of the range of doubles is
// refused (scenario::range_problem), as in a scenario file.
const CLI::Validator kDoubleRange(
    [](std::string& text) {
      const std::string range = scenario::range_problem(text);
      return range.empty() ? range : text + range;
    },
    "", "DOUBLE_RANGE");

// --law KEY and one --NAME flag per field name of any law (run/law_options.hpp).
struct LawFlags {
  std::string law;                            ///< the law's key; no default
  std::map<std::string, std::string> values;  ///< every flag, given or not
  CLI::App* command = nullptr;

  void add_to(CLI::App* cmd) {
    command = cmd;
    std::string keys;
    for (const auto& k : run::law_keys()) keys += (keys.empty() ? "" : " | ") + k;
    cmd->add_option("--law", law, "the law (required where no SCENARIO gives it): " + keys)
        ->check(CLI::IsMember(run::law_keys()));
    for (const auto& o : run::law_options()) cmd->add_option("--" + o.name, values[o.name], o.help);
  }
  /// "" when --law is given, else what the command says (a law chosen silently would be
  /// the wrong one for whoever forgot the flag).
  std::string missing_law() const {
    if (command->count("--law") > 0) return "";
    std::string keys;
    for (const auto& k : run::law_keys()) keys += (keys.empty() ? "" : ", ") + k;
    return "--law is required; the laws are: " + keys;
  }
  /// The flags given on the command line.
  std::map<std::string, std::string> given() const {
    std::map<std::string, std::string> out;
    for (const auto& [name, text] : values)
      if (command->count("--" + name) > 0) out[name] = text;
    return out;
  }
};

// The sampled flags both commands take: --sample-time, --sampled-safe, --kappa,
// --discretization.
struct SampledFlags {
  double sample_time = 1e-3;
  SampledParams<double> sampled;
  std::string discretization = "explicit";
  CLI::App* command = nullptr;
  void add_to(CLI::App* cmd, const char* time_help) {
    command = cmd;
    cmd->add_option("--sample-time", sample_time, time_help)->check(kDoubleRange);
    cmd->add_flag("--sampled-safe", sampled.safe,
                  "cap the law so that one sample cannot carry s across the surface (in the "
                  "map's nominal model)");
    cmd->add_option("--kappa", sampled.kappa,
                    "the cap's slope limit [1/s], (0, inf]: |v| <= min(|law|, kappa |s|) within "
                    "the layer, kappa T = 1 at most (default: 5 c1 with --c1, else inf, the "
                    "deadbeat cap)")
        ->check(kDoubleRange);
    cmd->add_option("--layer", sampled.layer,
                    "half-width [unit of s], [0, inf], of the layer the slope limit acts in; "
                    "outside it a sample may carry s to its edge (default: inf with --kappa, "
                    "else the reach of --noise in s, 3 sd; 0 is the deadbeat cap)")
        ->check(kDoubleRange);
    cmd->add_option("--discretization", discretization,
                    "explicit: law(s[k]); implicit: law(s[k+1]) on the map (backward Euler)")
        ->check(CLI::IsMember({"explicit", "implicit"}))
        ->each([this](const std::string& text) {
          sampled.discretization =
              text == "implicit" ? LawDiscretization::kImplicit : LawDiscretization::kExplicit;
        });
  }
  bool time_given() const { return command->count("--sample-time") > 0; }
  /// The sampled form with the rule of scenario::resolve_sampled where --kappa or --layer is
  /// not given: kappa 5 c1 (c1 > 0; else inf), the layer inf with --kappa, else 3 noise.
  SampledParams<double> resolved(double c1, double noise) const {
    return with_recommended_cap(sampled, command->count("--kappa") > 0,
                                command->count("--layer") > 0, c1,
                                SensorNoise<double>{.y_dot_sd = noise});
  }
  /// What is wrong with the combination of flags, or "" (c1: the map's, 0 for Euler).
  std::string problem(double c1) const {
    if (sampled.safe && command->count("--layer") > 0 && command->count("--kappa") == 0 &&
        c1 == 0.0)
      return "--layer bounds where a finite kappa acts: give --kappa, or --c1 for the rule's "
             "kappa = 5 c1";
    for (const char* flag : {"--kappa", "--layer"})
      if (command->count(flag) > 0 && !sampled.safe)
        return std::string(flag) + " belongs to the sampled-safe cap: give --sampled-safe with it";
    if (sampled.safe && sampled.discretization == LawDiscretization::kImplicit)
      return "choose one: --sampled-safe (the cap) or --discretization implicit, which never "
             "crosses the surface by itself";
    return "";
  }
};

// " (sampled-safe)", " (sampled-safe, kappa = 300)", " (implicit)" or "".
std::string sampled_words(const SampledParams<double>& sampled) {
  const std::string w = report::sampled_words(sampled);
  return w.empty() ? w : " (" + w + ")";
}

void print_band(const run::BandRequest& req, const SampledBand<double>& b, double T,
                const BandOptions& options) {
  if (std::isfinite(b.band))
    std::printf("band:             %.9g (%s)\n", b.band, band_method_key(b.method));
  std::printf("settles:          %s", settling_key(b.settling));
  if (b.cycle > 0) std::printf(", a cycle of %ld samples", b.cycle);
  std::printf("\n");
  if (b.samples_to_band >= 0)
    std::printf("samples to band:  %ld (%.9g s)\n", b.samples_to_band,
                static_cast<double>(b.samples_to_band) * T);
  if (const std::string note = run::band_note(req, b, options); !note.empty())
    std::printf("note:             %s\n", note.c_str());
}

// The map band analyses: --model euler|zoh, --c1 and --e2 (zoh).
struct MapFlags {
  std::string model;  ///< "" (zoh where --c1 is given, else euler), "euler" or "zoh"
  double c1 = 0.0;
  double e2 = 0.0;
  double noise = 0.0;
  double seed = 1;  ///< a whole number in [0, 2^53], as simulation.seed
  CLI::App* command = nullptr;
  void add_to(CLI::App* cmd) {
    command = cmd;
    cmd->add_option("--model", model,
                    "euler: s[k+1] = s[k] + T (v + d); zoh: the loop's exact one-step map of s "
                    "and e2 under zero-order hold (needs --c1; the default where --c1 is given)")
        ->check(CLI::IsMember({"euler", "zoh"}));
    cmd->add_option("--c1", c1, "surface slope c1 [1/s] of the zoh map, (0, inf)")
        ->check(kDoubleRange);
    cmd->add_option("--e2", e2, "e2 at the first sample (zoh map), finite (default 0)")
        ->check(kDoubleRange);
    cmd->add_option("--noise", noise,
                    "also iterate the map with Gaussian noise of this sd on the measured y' "
                    "[unit of s], [0, inf): p50 and p95 of |s| once settled, and the command's "
                    "mean change per sample")
        ->check(kDoubleRange);
    cmd->add_option("--seed", seed, "seed of --noise, an integer in [0, 2^53] (default 1)")
        ->check(kDoubleRange);
  }
  /// The c1 the request uses (0: the Euler map), or the error.
  std::variant<double, std::string> c1_used() const {
    const bool given = command->count("--c1") > 0;
    if (model == "zoh" && !given) return std::string("--model zoh needs --c1");
    if (model == "euler" && given)
      return std::string("--c1 is the zoh map's surface slope: not with --model euler");
    if (command->count("--seed") > 0 && command->count("--noise") == 0)
      return std::string("--seed is the seed of --noise: give --noise with it");
    if (!in_domain(seed, Domain::kWholeNumber))
      return "--seed = " + scenario::number_text(seed) + " is outside the allowed range " +
             domain_text(Domain::kWholeNumber);
    if (command->count("--e2") > 0 && (model == "euler" || !given))
      return std::string("--e2 is the zoh map's e2(0): give --c1 (and not --model euler)");
    if (given && !in_domain(c1, Domain::kPositive))
      return "--c1 = " + scenario::number_text(c1) + " is outside the allowed range " +
             domain_text(Domain::kPositive);
    return model == "euler" || !given ? 0.0 : c1;
  }
};

// band SCENARIO [--controller NAME] [--channel NAME]: the request from a scenario.
struct ScenarioBand {
  std::string file, controller, channel;
};

// The request a scenario's controller makes: its law and sampled form (the rule resolved),
// c1, the sample time, s and e2 at the first sample of the channel, the rate sensor's noise
// sd where --noise is not given (0 for an observer that estimates the rate). Errors name the
// flag that the scenario gives, or the controller or channel that is not there.
std::variant<run::BandRequest, std::string> scenario_band_request(const ScenarioBand& from,
                                                                  const LawFlags& flags,
                                                                  const MapFlags& mf,
                                                                  double disturbance,
                                                                  double* s0_out) {
  for (const char* flag : {"--law", "--sample-time", "--sampled-safe", "--kappa", "--layer",
                           "--discretization", "--model", "--c1", "--e2", "--s0"})
    if (flags.command->count(flag) > 0)
      return std::string(flag) + " is given by the scenario (" + from.file + ")";
  if (const auto given = flags.given(); !given.empty())
    return "--" + given.begin()->first + " is given by the scenario (" + from.file + ")";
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
  auto plant = scenario::make_plant(sc);
  int channel = 0;
  if (!from.channel.empty()) {
    channel = -1;
    std::string names;
    for (int c = 0; c < plant->channels(); ++c) {
      if (plant->channel_name(c) == from.channel) channel = c;
      names += (names.empty() ? "" : ", ") + plant->channel_name(c);
    }
    if (channel < 0)
      return "--channel " + from.channel + ": the plant's channels are " +
             (names.empty() ? std::string("one, unnamed") : names);
  }
  const Reference<double> r0 = scenario::make_reference(sc.reference)->at(0.0);
  const sim::ChannelSample m = scenario::first_samples(sc).at(static_cast<std::size_t>(channel));
  const double e2 = r0.xd_dot - m.x1_dot;
  const double T = sc.simulation.sample_time;
  double noise = mf.noise;
  if (mf.command->count("--noise") == 0)
    noise = sim::observer_estimates_rate(spec->observer) ? 0.0 : sc.instruments.noise(T).y_dot_sd;
  *s0_out = spec->params.c1 * (r0.xd - m.x1) + e2;
  return run::BandRequest{spec->law,       sim::config_key(spec->law),
                          spec->sampled,   T,
                          disturbance,     *s0_out,
                          spec->params.c1, e2,
                          noise,           static_cast<std::uint64_t>(mf.seed)};
}

// Analyses a checked request and prints it (source: a first line naming where it came from).
int run_band(const run::BandRequest& req, long max_samples, bool json, const std::string& source) {
  const BandOptions options{.max_samples = max_samples};
  const auto result = run::analyse(req, options);
  if (auto* err = std::get_if<std::string>(&result)) {
    std::fprintf(stderr, "band: %s\n", err->c_str());
    return 2;
  }
  const auto& b = std::get<SampledBand<double>>(result);
  for (const std::string& w : run::band_warnings(req))
    std::fprintf(stderr, "band: warning: %s\n", w.c_str());
  std::optional<run::NoisyBand> noisy;
  if (req.noise > 0.0) noisy = run::noisy_band(req, b);
  if (json) {
    nlohmann::json j = run::band_json(req, b, options);
    if (noisy) j["noise"] = run::noisy_json(req, *noisy);
    std::cout << j.dump() << '\n';
    return 0;
  }
  if (!source.empty()) std::printf("%s\n", source.c_str());
  const std::string words = sampled_words(req.sampled);
  if (req.c1 > 0.0)
    std::printf(
        "law %s%s, zoh map s[k+1] = s[k] - (c1 T)^2/2 e2[k] + T (1 + c1 T/2) (v + d), c1 = %g, "
        "T = %g s, d = %g, s0 = %g, e2(0) = %g\n",
        req.law_key.c_str(), words.c_str(), req.c1, req.sample_time, req.disturbance, req.s0,
        req.e2);
  else
    std::printf("law %s%s, euler map s[k+1] = s[k] + T (v + d), T = %g s, d = %g, s0 = %g\n",
                req.law_key.c_str(), words.c_str(), req.sample_time, req.disturbance, req.s0);
  print_band(req, b, req.sample_time, options);
  if (noisy)
    std::printf(
        "with noise:       sd %g on y' (seed %llu): |s| p50 %.4g, p95 %.4g; mean |du| %.4g a "
        "sample (%ld samples after %ld)\n",
        req.noise, static_cast<unsigned long long>(req.seed), noisy->p50, noisy->p95,
        noisy->mean_du, noisy->samples, noisy->warmup);
  return 0;
}

int band_of_scenario(const LawFlags& flags, const MapFlags& mf, const ScenarioBand& from,
                     double disturbance, long max_samples, bool json) {
  double s0 = 0.0;
  std::variant<run::BandRequest, std::string> made = std::string();
  try {
    made = scenario_band_request(from, flags, mf, disturbance, &s0);
  } catch (const scenario::ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  if (auto* err = std::get_if<std::string>(&made)) {
    std::fprintf(stderr, "band: %s\n", err->c_str());
    return 2;
  }
  const auto& req = std::get<run::BandRequest>(made);
  return run_band(req, max_samples, json,
                  "scenario " + from.file + ", controller " +
                      (from.controller.empty() ? std::string("(the first)") : from.controller) +
                      (from.channel.empty() ? "" : ", channel " + from.channel));
}

int band_command(const LawFlags& flags, const SampledFlags& sf, const MapFlags& mf,
                 const ScenarioBand& from, double disturbance, double s0, long max_samples,
                 bool json) {
  if (!from.file.empty()) return band_of_scenario(flags, mf, from, disturbance, max_samples, json);
  if (!from.controller.empty() || !from.channel.empty()) {
    std::fprintf(stderr, "band: --controller and --channel name a scenario's: give the scenario\n");
    return 2;
  }
  if (const std::string missing = flags.missing_law(); !missing.empty()) {
    std::fprintf(stderr, "band: %s (or give a SCENARIO)\n", missing.c_str());
    return 2;
  }
  auto made = run::law_from_values(flags.law, flags.given());
  if (auto* err = std::get_if<std::string>(&made)) {
    std::fprintf(stderr, "band: %s\n", err->c_str());
    return 2;
  }
  const auto c1 = mf.c1_used();
  if (auto* err = std::get_if<std::string>(&c1)) {
    std::fprintf(stderr, "band: %s\n", err->c_str());
    return 2;
  }
  if (const std::string p = sf.problem(std::get<double>(c1)); !p.empty()) {
    std::fprintf(stderr, "band: %s\n", p.c_str());
    return 2;
  }
  const double c1_used = std::get<double>(c1);
  const run::BandRequest req{std::get<sim::LawConfig>(made),
                             flags.law,
                             sf.resolved(c1_used, mf.noise),
                             sf.sample_time,
                             disturbance,
                             s0,
                             c1_used,
                             mf.e2,
                             mf.noise,
                             static_cast<std::uint64_t>(mf.seed)};
  return run_band(req, max_samples, json, "");
}

int reaching_time_command(const LawFlags& flags, double s0, const SampledFlags& sf, bool json) {
  if (const std::string missing = flags.missing_law(); !missing.empty()) {
    std::fprintf(stderr, "reaching-time: %s\n", missing.c_str());
    return 2;
  }
  auto made = run::law_from_values(flags.law, flags.given());
  if (auto* err = std::get_if<std::string>(&made)) {
    std::fprintf(stderr, "reaching-time: %s\n", err->c_str());
    return 2;
  }
  const auto& law = std::get<sim::LawConfig>(made);
  if (!in_domain(s0, Domain::kZeroOrNormal)) {
    std::fprintf(stderr, "reaching-time: --s0 = %s is outside the allowed range %s\n",
                 scenario::number_text(s0).c_str(), domain_text(Domain::kZeroOrNormal));
    return 2;
  }
  if (const std::string p = sf.problem(0.0); !p.empty()) {
    std::fprintf(stderr, "reaching-time: %s\n", p.c_str());
    return 2;
  }
  if (sf.sampled.active() && !sf.time_given()) {
    std::fprintf(stderr,
                 "reaching-time: --sampled-safe and --discretization act over one sample: give "
                 "--sample-time\n");
    return 2;
  }
  const run::BandRequest band_request{law, flags.law, sf.sampled, sf.sample_time, 0.0, s0};
  std::optional<SampledBand<double>> sampled;
  if (sf.time_given()) {
    const auto result = run::analyse(band_request);
    if (auto* err = std::get_if<std::string>(&result)) {
      std::fprintf(stderr, "reaching-time: %s\n", err->c_str());
      return 2;
    }
    sampled = std::get<SampledBand<double>>(result);
    for (const std::string& w : run::band_warnings(band_request))
      std::fprintf(stderr, "reaching-time: warning: %s\n", w.c_str());
  }
  // The closed form and the integration; a rounded crossing of an asymptotic law is not a
  // reaching time (run::reaching_row).
  const run::ReachingRow row = run::reaching_row(flags.law, law, s0, 100.0);
  if (json) {
    nlohmann::json j{{"law", flags.law}, {"s0", s0}};
    if (flags.law == "brl") j["brl_constant"] = brl_constant();  // Theorem 1's, BRL's alone
    j["analytic"] = row.kind == ReachKind::kFinite ? nlohmann::json(row.analytic) : nullptr;
    j["numeric"] = row.numeric ? nlohmann::json(*row.numeric) : nullptr;
    if (row.rounded_to_zero) j["numeric_rounded_to_zero"] = *row.rounded_to_zero;
    if (row.gave_up_after) j["numeric_gave_up_after_steps"] = *row.gave_up_after;
    if (!row.refused.empty()) j["numeric_not_computed"] = row.refused;
    if (row.disagreement) j["numeric_disagreement"] = *row.disagreement;
    j["kind"] = reach_kind_key(row.kind);
    if (sampled) j["sampled"] = run::band_json(band_request, *sampled);
    std::cout << j.dump() << '\n';
    return 0;
  }
  std::printf("law %s from s0 = %g\n", flags.law.c_str(), s0);
  switch (row.kind) {
    case ReachKind::kFinite:
      std::printf("closed form:  %.12g s\n", row.analytic);
      break;
    case ReachKind::kAsymptotic:
      std::printf("closed form:  asymptotic, no finite reaching time\n");
      break;
    case ReachKind::kNoClosedForm:
      std::printf("closed form:  none for these parameters\n");
      break;
  }
  if (row.numeric)
    std::printf("numeric:      %.12g s (Boost.Odeint Dormand-Prince, tolerance 1e-12)\n",
                *row.numeric);
  else if (row.gave_up_after)
    std::printf("numeric:      %s\n", row.refused.c_str());
  else if (!row.refused.empty())
    std::printf("numeric:      refused: %s\n", row.refused.c_str());
  else if (row.rounded_to_zero)
    std::printf(
        "numeric:      s = 0 not reached (s rounded to 0 at %.12g s; the law is "
        "asymptotic)\n",
        *row.rounded_to_zero);
  else
    std::printf("numeric:      s = 0 not reached within %g s\n", row.horizon);
  if (row.disagreement)
    std::printf("WARNING:      the numeric time disagrees with the closed form by %.3g %%\n",
                100.0 * *row.disagreement);
  if (flags.law == "brl") std::printf("Theorem 1 C = %.12f\n", brl_constant());
  if (sampled) {
    std::printf("sampled every %g s%s, euler map:\n", sf.sample_time,
                sampled_words(sf.sampled).c_str());
    print_band(band_request, *sampled, sf.sample_time, BandOptions{});
  }
  return 0;
}

// The key tables of one section, or of all under ### headings when none is given.
int keys_command(const std::string* section, bool dictionary, const std::string& update) {
  try {
    if (!update.empty()) {
      if (section || dictionary) throw std::invalid_argument("--update takes no section");
      std::ifstream in(update, std::ios::binary);
      if (!in) throw std::invalid_argument(update + ": cannot read it");
      const std::string doc{std::istreambuf_iterator<char>(in), {}};
      const std::string now = scenario::schema_update(doc);
      if (now == doc) return 0;
      const std::filesystem::path tmp = update + ".update-tmp";
      report::OutputFile f(tmp);
      f.stream() << now;
      f.commit();
      std::filesystem::rename(tmp, update);
      std::cout << "keys: updated the key tables of " << update << "\n";
      return 0;
    }
    if (dictionary) {
      if (section) throw std::invalid_argument("--dictionary takes no section");
      std::cout << scenario::schema_dictionary();
      return 0;
    }
    if (section) {
      std::cout << scenario::schema_markdown(*section);
      return 0;
    }
    std::string all;
    for (const auto& s : scenario::schema_sections())
      all += (all.empty() ? "### " : "\n### ") + s + "\n\n" + scenario::schema_markdown(s);
    std::cout << all;
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "keys: %s\n", e.what());
    return 2;
  }
}

}  // namespace

// Prints the scenario's sampling warnings (errors under --strict); false when strict and any.
bool sampling_ok(const std::string& file, const scenario::Scenario& sc, bool strict) {
  const auto warnings = scenario::sampling_warnings(sc);
  for (const auto& w : warnings)
    std::fprintf(stderr, "%s: %s: %s: %s\n", file.c_str(), strict ? "error" : "warning",
                 w.key.c_str(), w.text.c_str());
  return !(strict && !warnings.empty());
}

namespace {
// --seed: CLI11 would wrap -1 and saturate 2^64 into a uint64_t without a word.
bool parse_seed(const char* command, const std::string& text, std::uint64_t& seed) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  std::uint64_t value = 0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (text.empty() || text[0] == '-' || text[0] == '+' || ec != std::errc() || ptr != end) {
    std::fprintf(stderr, "%s: --seed %s: expected an integer in [0, 18446744073709551615]\n",
                 command, scenario::one_line(text).c_str());
    return false;
  }
  seed = value;
  return true;
}

// --format: "csv", "mat" or both, comma-separated; false (with the error printed) otherwise.
bool trace_formats(const std::string& text, run::RunOptions& opt) {
  opt.csv = opt.mat = false;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string f = text.substr(start, end - start);
    if (f == "csv") {
      opt.csv = true;
    } else if (f == "mat") {
      opt.mat = true;
    } else {
      std::fprintf(stderr, "run: --format %s: expected csv, mat or csv,mat\n",
                   scenario::one_line(text).c_str());
      return false;
    }
    start = end + 1;
  }
  if (opt.mat && !report::mat_available()) {
    std::fprintf(stderr,
                 "run: --format mat: this adrcsm was built without .mat output "
                 "(configure with -DADRCSM_WITH_MATLAB=ON and libmatio)\n");
    return false;
  }
  return true;
}
}  // namespace

// The command word before CLI11 parses: `adrcsm help [COMMAND]` prints the help of the
// command or of them all (exit 0); a word that names no command is refused with the nearest
// one suggested (exit 2), where CLI11 would say "A subcommand is required"; no word at all
// lists the commands. nullopt: parse as usual.
std::optional<int> command_word(CLI::App& app, int argc, char** argv) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  const std::string list = scenario::join(names);
  int at = 1;
  while (at < argc && argv[at][0] == '-') {
    const std::string flag = argv[at];
    if (flag == "-h" || flag == "--help" || flag == "--version") return std::nullopt;
    ++at;
  }
  if (at == argc) {
    std::fprintf(stderr,
                 "adrcsm: a command is required: %s (adrcsm help COMMAND for its options)\n",
                 list.c_str());
    return 2;
  }
  const std::string word = argv[at];
  if (word == "help") {
    if (at + 1 == argc) {
      std::cout << app.help();
      return 0;
    }
    const std::string topic = argv[at + 1];
    if (std::find(names.begin(), names.end(), topic) != names.end()) {
      try {
        app.parse(topic + " --help", false);  // as `adrcsm COMMAND --help` prints it
      } catch (const CLI::ParseError& e) {
        return app.exit(e);
      }
      return 0;
    }
    const std::string near = scenario::Reader::suggest(topic, names);
    std::fprintf(stderr, "adrcsm help: no command '%s'%s; commands: %s\n",
                 scenario::one_line(topic).c_str(),
                 near.empty() ? "" : (" (did you mean '" + near + "'?)").c_str(), list.c_str());
    return 2;
  }
  if (std::find(names.begin(), names.end(), word) != names.end()) return std::nullopt;
  const std::string near = scenario::Reader::suggest(word, names);
  std::fprintf(stderr,
               "adrcsm: no command '%s'%s; commands: %s (adrcsm help COMMAND for its "
               "options)\n",
               scenario::one_line(word).c_str(),
               near.empty() ? "" : (" (did you mean '" + near + "'?)").c_str(), list.c_str());
  return 2;
}

int main(int argc, char** argv) {
  // First, before any thread: Ctrl-C and SIGTERM take this process's staging folders along.
  report::remove_staging_on_signals();
  sweep::MpiSession mpi(&argc, &argv);
  CLI::App app{"adrcsm: active disturbance rejection control with sliding modes", "adrcsm"};
  app.require_subcommand(1);
  app.fallthrough();  // --quiet works before or after the subcommand
  app.set_version_flag("--version", std::string("adrcsm ") + ADRCSM_VERSION,
                       "print the version and exit");
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "no progress lines on stderr");

  std::string scenario_file;
  std::string out_dir;
  std::vector<std::string> sets;
  bool no_figures = false;
  bool strict = false;
  const char* strict_help = "sampling warnings are errors (exit status 2)";
  long decimate = 1;
  auto* run = app.add_subcommand("run", "simulate a scenario and write its outputs");
  run->add_option("scenario", scenario_file, "scenario file (TOML)")->required();
  run->add_option("-o,--output", out_dir, "output directory (default out/<scenario name>)");
  run->add_option("--set", sets, "override a scenario key: key=value")->take_all();
  run->add_flag("--no-figures", no_figures, "skip the gnuplot figures");
  run->add_flag("--strict", strict, strict_help);
  run->add_option("--decimate", decimate, "keep every N-th trace row")
      ->check(CLI::Range(1L, 1000000000L));
  std::string formats = "csv";
  run->add_option("--format", formats, "trace files: csv, mat or csv,mat (default csv)");

  auto* check = app.add_subcommand("check", "validate a scenario file");
  check->add_option("scenario", scenario_file, "scenario file (TOML)")->required();
  check->add_option("--set", sets, "override a scenario key: key=value")->take_all();
  check->add_flag("--strict", strict, strict_help);

  LawFlags lf;
  double s0 = 6.0;
  bool json = false;
  auto* rt = app.add_subcommand("reaching-time", "closed-form and numerical reaching time");
  lf.add_to(rt);
  rt->add_option("--s0", s0,
                 std::string("initial sliding variable, ") + domain_text(Domain::kZeroOrNormal))
      ->check(kDoubleRange);
  rt->add_flag("--json", json, "print one JSON object");
  SampledFlags rt_sampled;
  rt_sampled.add_to(rt, "also analyse the map sampled every T seconds, (0, inf)");

  LawFlags band_law;
  SampledFlags band_sampled;
  MapFlags band_map;
  double disturbance = 0.0;
  double band_s0 = 6.0;
  auto* band = app.add_subcommand(
      "band",
      "the band the sampled map of s settles into (euler, or the loop's zoh map with --c1), in "
      "its nominal model: noise, the observer's error and gain mismatch are outside it");
  band_law.add_to(band);
  band_sampled.add_to(band, "sample time T [s], (0, inf) (default 0.001)");
  band_map.add_to(band);
  band->add_option("--disturbance", disturbance,
                   "constant matched disturbance d added to s', finite (default 0)")
      ->check(kDoubleRange);
  band->add_option("--s0", band_s0,
                   std::string("initial sliding variable, ") + domain_text(Domain::kZeroOrNormal))
      ->check(kDoubleRange);
  long band_budget = BandOptions{}.max_samples;
  band->add_option("--max-samples", band_budget,
                   "budget of map evaluations for each pass of the iteration (default 1e7)")
      ->check(CLI::Range(1L, 1000000000L));
  band->add_flag("--json", json, "print one JSON object");
  ScenarioBand band_from;
  band->add_option("scenario", band_from.file,
                   "a scenario: its controller --controller (law, sampled form, c1), sample time, "
                   "first sample's s and e2, and rate noise (--noise); the zoh map");
  band->add_option("--controller", band_from.controller,
                   "the scenario's controller (default: the first)");
  band->add_option("--channel", band_from.channel,
                   "the plant's channel whose first sample starts the map (default: the first)");

  std::string scenario_dir = ADRCSM_SCENARIO_DIR;
  std::string reproduce_out = "out/reproduction";
  auto* rep = app.add_subcommand("reproduce", "run every paper scenario and write report.md");
  rep->add_option("-o,--output", reproduce_out, "output directory");
  rep->add_option("--scenarios", scenario_dir, "directory of scenario files");

  sweep::SweepOptions sw;
  auto* swp = app.add_subcommand(
      "sweep", "run a scenario over a grid and/or Monte Carlo draws, at most " +
                   std::to_string(sweep::kMaxSweepRuns) +
                   " runs in all (the product of the --grid COUNTs and --samples)");
  swp->add_option("scenario", sw.scenario, "scenario file (TOML)")->required();
  swp->add_option(
         "--grid", sw.grids,
         "KEY=START:STOP:COUNT (inclusive, COUNT in [1, 1000000]); several make the product")
      ->take_all();
  swp->add_option("--vary", sw.varies, "KEY=uniform(A,B) or KEY=normal(MEAN,SD)")->take_all();
  swp->add_option("--samples", sw.samples,
                  "Monte Carlo draws per grid point; grid points x samples at most " +
                      std::to_string(sweep::kMaxSweepRuns))
      ->check(CLI::Range(1L, sweep::kMaxSweepRuns));
  std::string seed_text;
  swp->add_option("--seed", seed_text,
                  "seed of the Monte Carlo streams, an integer in [0, 18446744073709551615] "
                  "(default 1)");
  swp->add_option("--jobs", sw.jobs, "threads")->check(CLI::Range(1, sweep::kMaxJobs));
  swp->add_option("--set", sw.sets, "override a scenario key in every run")->take_all();
  std::string sweep_out;
  swp->add_option("-o,--output", sweep_out, "output directory (default out/<scenario>-sweep)");
  std::string sweep_formats = "csv";
  swp->add_option("--format", sweep_formats, "csv (default) or csv,mat: sweep.mat as well");
  swp->add_option("--metric", sw.metrics,
                  "the metrics of summary.md, stats.json and the figures: names, several times "
                  "or comma-separated, or all (default steady_error,settling_time,"
                  "chattering_index)")
      ->take_all();
  swp->add_option("--controllers", sw.controllers,
                  "the controllers that run (names, several times or comma-separated; default: "
                  "the one whose keys are swept when all are one controller's, else all)")
      ->take_all();
  swp->add_flag("--log", sw.log, "log scales in the figures wherever the values are positive");
  swp->add_option("--trace-run", sw.trace_run, "also write traces and figures of this run")
      ->check(CLI::NonNegativeNumber);
  swp->add_flag("--no-figures", no_figures, "skip the figure");

  tune::TuneOptions tn;
  auto* tun = app.add_subcommand(
      "tune",
      "find gains that minimise a formula in the metrics, under constraints (docs/tuning.md)");
  tun->add_option("scenario", tn.scenario, "scenario file (TOML)")->required();
  tun->add_option("--controller", tn.controller,
                  "the controller to tune (default: the scenario's only one)");
  tun->add_option("--free", tn.frees,
                  "KEY=LO:HI[:log|:linear], a key to search in [LO, HI] (log by default when "
                  "LO > 0 and HI >= 100 LO); several")
      ->take_all();
  tun->add_option("--objective", tn.objective,
                  "the formula to minimise in the metric names, e.g. \"itae + 1e-4*tv_u\"");
  tun->add_option("--constraint", tn.constraints,
                  "\"LHS <= RHS\" or \"LHS >= RHS\" in the metric names, e.g. \"u_max_abs <= 50\"; "
                  "several")
      ->take_all();
  tun->add_option("--vary", tn.varies, "KEY=uniform(A,B) or KEY=normal(MEAN,SD): robust tuning")
      ->take_all();
  tun->add_option("--samples", tn.samples, "Monte Carlo draws per evaluation (the same for each)")
      ->check(CLI::Range(1L, sweep::kMaxSweepRuns));
  tun->add_option("--statistic", tn.statistic,
                  "mean, p95 or max: how an evaluation's draws are reduced (default p95)");
  tun->add_option("--budget", tn.budget, "evaluations in all (default 100)")
      ->check(CLI::Range(1L, sweep::kMaxSweepRuns));
  std::string tune_seed;
  tun->add_option("--seed", tune_seed,
                  "seed of the Monte Carlo draws, an integer in [0, 18446744073709551615] "
                  "(default 1)");
  tun->add_option("--jobs", tn.jobs, "threads for the draws of an evaluation")
      ->check(CLI::Range(1, sweep::kMaxJobs));
  tun->add_option("--set", tn.sets, "override a scenario key in every run")->take_all();
  std::string tune_out;
  tun->add_option("-o,--output", tune_out, "output directory (default out/<scenario>-tune)");
  tun->add_flag("--no-figures", no_figures, "skip the figures");

  std::string keys_section;
  auto* keys = app.add_subcommand("keys", "print the scenario key tables (Markdown)");
  keys->add_option(
      "section", keys_section,
      "laws, observers, controller, reference, joint-pair, sensor or actuator (default: all)");
  bool keys_dictionary = false;
  keys->add_flag("--dictionary", keys_dictionary,
                 "print every key, type and choice as a libFuzzer dictionary instead");
  std::string keys_update;
  keys->add_option("--update", keys_update,
                   "rewrite the generated tables of this Markdown file (docs/scenarios.md)");

  if (const auto early = command_word(app, argc, argv)) return *early;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (*keys)
      return keys_command(keys->count("section") > 0 ? &keys_section : nullptr, keys_dictionary,
                          keys_update);
    if (*rt) return reaching_time_command(lf, s0, rt_sampled, json);
    if (*band)
      return band_command(band_law, band_sampled, band_map, band_from, disturbance, band_s0,
                          band_budget, json);
    if (*rep) return run::reproduce(scenario_dir, reproduce_out, quiet);
    if (*tun) {
      if (tun->count("--seed") > 0 && !parse_seed("tune", tune_seed, tn.seed)) return 2;
      tn.figures = !no_figures;
      tn.quiet = quiet;
      tn.out_dir = tune_out.empty()
                       ? std::filesystem::path("out") / (tn.scenario.stem().string() + "-tune")
                       : std::filesystem::path(tune_out);
      return tune::run(tn);
    }
    if (*swp) {
      if (swp->count("--seed") > 0 && !parse_seed("sweep", seed_text, sw.seed)) return 2;
      sw.figures = !no_figures;
      {
        run::RunOptions sweep_files;
        if (!trace_formats(sweep_formats, sweep_files)) return 2;
        if (!sweep_files.csv) {
          std::fprintf(stderr,
                       "sweep: --format %s: sweep.csv is always written; csv,mat adds "
                       "sweep.mat\n",
                       scenario::one_line(sweep_formats).c_str());
          return 2;
        }
        sw.mat = sweep_files.mat;
      }
      sw.quiet = quiet || sweep::mpi_rank() != 0;
      if (sweep_out.empty())
        sweep_out =
            (std::filesystem::path("out") / (sw.scenario.stem().string() + "-sweep")).string();
      sw.out_dir = sweep_out;
      return sweep::run(sw);
    }
    const scenario::Scenario sc = scenario::load(scenario_file, sets);
    if (!sampling_ok(scenario_file, sc, strict)) return 2;
    if (*check) {
      const std::size_t n = sc.reaching ? sc.reaching->laws.size() : sc.controllers.size();
      std::printf("%s: ok (%zu %s%s)\n", scenario_file.c_str(), n,
                  sc.reaching ? "reaching law" : "controller", n == 1 ? "" : "s");
      return 0;
    }
    run::RunOptions opt{
        out_dir.empty() ? std::filesystem::path("out") / sc.name : std::filesystem::path(out_dir),
        !no_figures, quiet, decimate};
    if (!trace_formats(formats, opt)) return 2;
    const run::RunOutcome outcome = run::run_scenario(sc, opt);
    if (!quiet) std::fprintf(stderr, "%s: outputs in %s\n", sc.name.c_str(), opt.out_dir.c_str());
    return outcome.ok ? 0 : 1;
  } catch (const scenario::ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adrcsm: %s\n", e.what());
    return 1;
  }
}
