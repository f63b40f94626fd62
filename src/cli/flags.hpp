// The adrcsm command's flags and checks that more than one subcommand shares: a law from
// flags, its sampled form, the map band analyses' flags, --seed, --format and the scenario's
// sampling warnings. CLI11 wiring, as a library the command and its tests link.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <map>
#include <string>
#include <variant>

#include "adrcsm/sampled.hpp"
#include "run/law_options.hpp"
#include "run/run.hpp"
#include "scenario/reader.hpp"
#include "scenario/scenario.hpp"

namespace adrcsm::cli {

extern const CLI::Validator kDoubleRange;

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

/// Prints the scenario's sampling warnings (errors under --strict); false when strict and any.
bool sampling_ok(const std::string& file, const scenario::Scenario& sc, bool strict);
/// --seed: CLI11 would wrap -1 and saturate 2^64 into a uint64_t without a word.
bool parse_seed(const char* command, const std::string& text, std::uint64_t& seed);
/// --format: "csv", "mat" or both, comma-separated; false (with the error printed) otherwise.
bool trace_formats(const std::string& text, run::RunOptions& opt);

}  // namespace adrcsm::cli
