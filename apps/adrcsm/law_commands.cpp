// adrcsm reaching-time and adrcsm band: a law's reaching time, and the band its sampled map
// settles into, from flags or from a scenario's controller.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "run/band.hpp"
#include "run/band_text.hpp"
#include "scenario/error.hpp"

namespace adrcsm::cli {
namespace {

// band SCENARIO: a flag the scenario gives is refused, naming the file.
std::string flag_given_by_scenario(const LawFlags& flags, const std::string& file) {
  for (const char* flag : {"--law", "--sample-time", "--sampled-safe", "--kappa", "--layer",
                           "--discretization", "--model", "--c1", "--e2", "--s0"})
    if (flags.command->count(flag) > 0)
      return std::string(flag) + " is given by the scenario (" + file + ")";
  if (const auto given = flags.given(); !given.empty())
    return "--" + given.begin()->first + " is given by the scenario (" + file + ")";
  return "";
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
  } else {
    std::cout << run::band_text(req, b, noisy, options, source);
  }
  return 0;
}

int band_of_scenario(const LawFlags& flags, const MapFlags& mf, run::ScenarioBandSource from,
                     long max_samples, bool json) {
  if (const std::string flag = flag_given_by_scenario(flags, from.file); !flag.empty()) {
    std::fprintf(stderr, "band: %s\n", flag.c_str());
    return 2;
  }
  if (mf.command->count("--noise") > 0) from.noise = mf.noise;
  from.seed = static_cast<std::uint64_t>(mf.seed);
  std::variant<run::BandRequest, std::string> made = std::string();
  try {
    made = run::scenario_band_request(from);
  } catch (const scenario::ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  if (auto* err = std::get_if<std::string>(&made)) {
    std::fprintf(stderr, "band: %s\n", err->c_str());
    return 2;
  }
  return run_band(std::get<run::BandRequest>(made), max_samples, json,
                  run::scenario_band_source(from));
}

int band(const LawFlags& flags, const SampledFlags& sf, const MapFlags& mf,
         const run::ScenarioBandSource& from, double s0, long max_samples, bool json) {
  if (!from.file.empty()) return band_of_scenario(flags, mf, from, max_samples, json);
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
                             from.disturbance,
                             s0,
                             c1_used,
                             mf.e2,
                             mf.noise,
                             static_cast<std::uint64_t>(mf.seed)};
  return run_band(req, max_samples, json, "");
}

int reaching_time(const LawFlags& flags, double s0, const SampledFlags& sf, bool json) {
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
  if (json)
    std::cout << run::reaching_json(row, band_request, sampled).dump() << '\n';
  else
    std::cout << run::reaching_text(row, band_request, sampled);
  return 0;
}

}  // namespace

Command reaching_time_command(CLI::App& app) {
  struct Flags {
    LawFlags law;
    SampledFlags sampled;
    double s0 = 6.0;
    bool json = false;
  };
  auto f = std::make_shared<Flags>();
  auto* cmd = app.add_subcommand("reaching-time", "closed-form and numerical reaching time");
  f->law.add_to(cmd);
  cmd->add_option("--s0", f->s0,
                  std::string("initial sliding variable, ") + domain_text(Domain::kZeroOrNormal))
      ->check(kDoubleRange);
  cmd->add_flag("--json", f->json, "print one JSON object");
  f->sampled.add_to(cmd, "also analyse the map sampled every T seconds, (0, inf)");
  return {cmd, [f] { return reaching_time(f->law, f->s0, f->sampled, f->json); }};
}

Command band_command(CLI::App& app) {
  struct Flags {
    LawFlags law;
    SampledFlags sampled;
    MapFlags map;
    run::ScenarioBandSource from;
    double s0 = 6.0;
    long budget = BandOptions{}.max_samples;
    bool json = false;
  };
  auto f = std::make_shared<Flags>();
  auto* cmd = app.add_subcommand(
      "band",
      "the band the sampled map of s settles into (euler, or the loop's zoh map with --c1), in "
      "its nominal model: noise, the observer's error and gain mismatch are outside it");
  f->law.add_to(cmd);
  f->sampled.add_to(cmd, "sample time T [s], (0, inf) (default 0.001)");
  f->map.add_to(cmd);
  cmd->add_option("--disturbance", f->from.disturbance,
                  "constant matched disturbance d added to s', finite (default 0)")
      ->check(kDoubleRange);
  cmd->add_option("--s0", f->s0,
                  std::string("initial sliding variable, ") + domain_text(Domain::kZeroOrNormal))
      ->check(kDoubleRange);
  cmd->add_option("--max-samples", f->budget,
                  "budget of map evaluations for each pass of the iteration (default 1e7)")
      ->check(CLI::Range(1L, 1000000000L));
  cmd->add_flag("--json", f->json, "print one JSON object");
  cmd->add_option("scenario", f->from.file,
                  "a scenario: its controller --controller (law, sampled form, c1), sample time, "
                  "first sample's s and e2, and rate noise (--noise); the zoh map");
  cmd->add_option("--controller", f->from.controller,
                  "the scenario's controller (default: the first)");
  cmd->add_option("--channel", f->from.channel,
                  "the plant's channel whose first sample starts the map (default: the first)");
  return {cmd,
          [f] { return band(f->law, f->sampled, f->map, f->from, f->s0, f->budget, f->json); }};
}

}  // namespace adrcsm::cli
