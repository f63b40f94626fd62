// adrcsm scenario files: TOML -> validated configuration.
//
// A scenario names a plant, a reference, one or more controllers and the metrics window
// (see docs/scenarios.md for every key), or, with a [reaching] table, a comparison of
// reaching laws on s' = law(s) alone. Every error is one line
//   FILE:LINE: KEY: what is wrong; allowed: ...
// and unknown keys get the nearest valid name suggested; a ScenarioError holds every error
// of the file (at most Diagnostics::kMaxShown), one a line.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "../sim/any_controller.hpp"
#include "../sim/instruments.hpp"
#include "../sim/joint_pair.hpp"
#include "../sim/metrics.hpp"
#include "../sim/paper_plants.hpp"
#include "../sim/plants.hpp"
#include "../sim/reference.hpp"
#include "../sim/simulate.hpp"
#include "error.hpp"

namespace adrcsm::scenario {

/// Largest simulation.substeps.
inline constexpr int kMaxSubsteps = 10000;
/// Largest number of samples one run may have (duration / sample_time).
inline constexpr double kMaxSamples = 1e9;
/// Largest number of written samples of a [reaching] scenario (they are held in memory).
inline constexpr double kMaxReachingSamples = 1e7;

/// The plant a scenario names: its [plant] model key selects the alternative.
using PlantSpec = sim::PlantConfig;
/// The reference a scenario names: its [reference] signal key selects the alternative.
using ReferenceSpec = sim::ReferenceConfig;

struct ControllerSpec {
  std::string name;
  ControllerParams<double> params;
  std::vector<double> b0_per_channel;  ///< empty: params.b0 on every channel
  bool b0_from_plant = false;          ///< joint-pair without b0: each joint's nominal b
  sim::LawConfig law;
  /// law.sampled_safe, law.kappa, law.layer, law.discretization: the law's sampled form
  /// (sampled.hpp), with kappa and the layer resolved by resolve_sampled() where not given.
  SampledParams<double> sampled;
  bool kappa_given = false;  ///< law.kappa was given
  bool layer_given = false;  ///< law.layer was given
  sim::ObserverConfig observer;
};

/// The cap's kappa and layer where the law's table gives neither or one (docs/maths.md, "The
/// slope limit and the layer"; the rule is adrcsm::with_recommended_cap): kappa absent is
/// recommended_kappa(c1) = 5 c1; the layer absent is inf (the slope limit everywhere) when kappa is
/// given, and otherwise the reach of the sensors' noise in s, noise_layer(c1,
/// instruments.noise(T)), 0 (the deadbeat cap) without noise; an observer that estimates the rate
/// (LESO) never reads y', whose noise is then left out (its estimate's own noise, y's through the
/// observer, is not modelled). Nothing changes for a law without the cap.
void resolve_sampled(ControllerSpec& controller, const sim::InstrumentsSpec& instruments,
                     double sample_time);

struct NamedLaw {
  std::string name;
  sim::LawConfig law;
};

/// A [reaching] scenario: every law integrated from s0 on s' = law(s).
struct ReachingSpec {
  double s0 = 6.0;
  double duration = 2.0;
  double sample_time = 1e-3;  ///< spacing of the written samples
  std::vector<NamedLaw> laws;
};

/// The [plot] table: the words the figures' axes name the units with.
struct PlotSpec {
  std::string output_unit = "output units";      ///< x1, xd, e1 (e2 and e3 per time unit)
  std::string input_unit = "plant input units";  ///< u
  std::string time_unit = "s";                   ///< t
};

/// A [[target]] of the reproduction report: metric(controller) / metric(reference) <= at_most.
struct Target {
  std::string metric, controller, reference;
  double at_most = 1.0;
};

struct Scenario {
  std::string name;
  std::string description;
  std::filesystem::path file;
  sim::SimConfig simulation;
  PlantSpec plant;
  /// The plant's channels, a name each ("" for a single channel), from the plant the reader
  /// built to check the file: what sweeps, tunes and reports ask without building one.
  std::vector<std::string> channel_names;
  /// [plant.parameters]: every numeric plant key and expression may use them; each is used.
  sim::Parameters plant_parameters;
  /// [sensor], [actuator] and [disturbance]: the same layer around every plant model.
  sim::InstrumentsSpec instruments;
  ReferenceSpec reference;
  std::vector<ControllerSpec> controllers;
  sim::MetricsConfig metrics;
  PlotSpec plot;
  std::optional<ReachingSpec> reaching;
  /// [band_study] sample_times: each controller also runs at each of these sample times and
  /// band-study.csv records the band of s it settles into, simulated and computed.
  std::vector<double> band_study;
  /// [noise_study] y_dot_noise: each controller also runs with sensor.y_dot.noise at each of
  /// these standard deviations [output units/s] (the sampled-safe rule resolved for each).
  std::vector<double> noise_study;
  /// [[target]] tables: ratios of metrics between controllers that the report checks.
  std::vector<Target> targets;
  /// The [paper] table, kept as data for the side-by-side report: paper.<controller>.<metric>.
  std::map<std::string, std::map<std::string, double>> paper_values;
  std::string paper_source;  ///< paper.source, e.g. "Table 2"
  /// paper.error_unit: "rad" (default, as simulated) or "deg" (the paper's errors are in
  /// degrees; the report converts e1-based metrics of ours to degrees beside them).
  std::string paper_error_unit = "rad";
};

/// Reads and validates a scenario. overrides are "key=value" strings applied before
/// validation (keys as in the file; a controller is named by its name:
/// controller.BRL.law.epsilon=50). Throws ScenarioError.
Scenario load(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

/// load() of a file's text already read: errors name `file` and their lines in `text`.
Scenario load_text(const std::string& text, const std::filesystem::path& file,
                   const std::vector<std::string>& overrides = {});

/// A scenario file read once and loaded with different overrides (sweeps). Each load()
/// parses the kept text afresh: a copied toml table loses its source positions, and errors
/// must name the same FILE:LINE as `adrcsm check` does.
class ScenarioFile {
 public:
  /// Reads and parses the file; throws ScenarioError "FILE:LINE: what" or "FILE: cannot read".
  explicit ScenarioFile(const std::filesystem::path& file);
  /// load(file, overrides) without reading the file again. Throws ScenarioError.
  Scenario load(const std::vector<std::string>& overrides) const;
  const std::filesystem::path& path() const { return file_; }

 private:
  std::filesystem::path file_;
  std::string text_;
};

}  // namespace adrcsm::scenario
