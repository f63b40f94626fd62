// adrcsm runner: the noise study of a scenario ([noise_study] y_dot_noise): every controller
// run again with each standard deviation of the rate sensor's noise, the sampled-safe rule
// resolved again for it (scenario::resolve_sampled), and the metrics that show chattering.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "report/writers.hpp"
#include "scenario/scenario.hpp"

namespace adrcsm::run {

struct NoiseStudyRow {
  std::string controller, channel;
  double y_dot_noise;    ///< sensor.y_dot.noise of the run [output units/s]
  std::string sampled;   ///< the law's sampled form at that noise (report::sampled_words)
  sim::Metrics metrics;  ///< NaN where the run stopped early
  bool completed;
};

/// The metrics the study writes, in order.
inline constexpr const char* kNoiseStudyMetrics[] = {"tv_u", "iau", "steady_error", "reaching_time",
                                                     "reaching_level"};

/// Runs the study (nothing when sc.noise_study is empty).
std::vector<NoiseStudyRow> noise_study(const scenario::Scenario& sc);

/// noise-study.csv (one row per controller, channel and noise level) and, with figures,
/// <name>-noise: tv_u against the noise level, one series per controller (log y); returns
/// the figure files and any figure message in `figure_files` / `message`.
void write_noise_study(const std::filesystem::path& out_dir, const scenario::Scenario& sc,
                       const std::vector<NoiseStudyRow>& rows, bool figures,
                       std::vector<std::filesystem::path>& figure_files, std::string& message);

}  // namespace adrcsm::run
