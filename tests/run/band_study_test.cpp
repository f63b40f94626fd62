// The band study of a scenario ([band_study]): its CSVs and its two figures, drawn through the
// runner library in-process.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "run/run.hpp"
#include "scenario/scenario.hpp"
#include "support/files.hpp"
#include "support/scenarios.hpp"
#include "support/temp_dir.hpp"

namespace {

using adrcsm_test::TempDir;

// CRL and PRL as published and sampled-safe on the nominal plant, two sample times.
const std::string kBandStudy =
    "name = \"bs\"\n" + adrcsm_test::nominal_tables("0.5") +
    "[metrics]\nsteady_window = 0.2\n[band_study]\nsample_times = [1e-3, 2e-3]\n" +
    adrcsm_test::model_controller("CRL", "10.0", R"(type = "crl", epsilon = 30.0)") +
    adrcsm_test::model_controller("PRL", "10.0", R"(type = "prl", epsilon = 30.0, alpha = 0.5)") +
    adrcsm_test::model_controller("CRL-safe", "10.0",
                                  R"(type = "crl", epsilon = 30.0, sampled_safe = true)") +
    adrcsm_test::model_controller(
        "PRL-safe", "10.0", R"(type = "prl", epsilon = 30.0, alpha = 0.5, sampled_safe = true)");

// The points of each curve of a figure's .data.csv, by the label of its block ("# LABEL,
// panel 1").
std::map<std::string, std::vector<std::pair<double, double>>> curves(const std::string& text) {
  std::map<std::string, std::vector<std::pair<double, double>>> out;
  std::string label;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      label = line.substr(2, line.rfind(", panel") - 2);
      continue;
    }
    const auto comma = line.find(',');
    out[label].emplace_back(std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1)));
  }
  return out;
}

// The finite (sample_time, value) rows of `column` of band-vs-T.csv.
std::vector<std::pair<double, double>> column(const std::filesystem::path& csv,
                                              const std::string& name) {
  const auto rows = adrcsm_test::read_csv(csv);
  const auto& header = rows.at(0);
  const auto at =
      static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  EXPECT_LT(at, header.size()) << name;
  std::vector<std::pair<double, double>> out;
  for (std::size_t r = 1; r < rows.size() && at < header.size(); ++r) {
    const double v = std::stod(rows[r][at]);
    if (std::isfinite(v)) out.emplace_back(std::stod(rows[r][0]), v);
  }
  return out;
}

TEST(BandStudy, DrawsBothFiguresWithEverySeriesInTheirStyle) {
  const TempDir dir;
  const auto sc = adrcsm::scenario::load(dir.write("bs.toml", kBandStudy));
  adrcsm::run::RunOptions options;
  options.out_dir = dir / "out";
  options.quiet = true;
  const auto outcome = adrcsm::run::run_scenario(sc, options);
  ASSERT_TRUE(outcome.ok) << outcome.figure_message;
  EXPECT_EQ(outcome.figure_message, "");
  for (const std::string stem : {"bs-band", "bs-band-safe"})
    EXPECT_NE(std::find(outcome.figures.begin(), outcome.figures.end(), stem + ".png"),
              outcome.figures.end())
        << stem;
  // The laws as published: a computed line and simulated points per controller, the
  // sampled-safe ones simulated points; each curve drawn from its own column of
  // band-vs-T.csv, in its own style: a colour per law, and a point shape per law (a filled
  // circle, then an open one) so that coinciding bands stay visible.
  const auto out = dir / "out";
  const std::string gp = adrcsm_test::read_file(out / "bs-band.gp");
  const std::string safe = adrcsm_test::read_file(out / "bs-band-safe.gp");
  for (const char* style : {"lines lw 1.5 lc 1", "points pt 7 ps 0.8 lc 1", "lines lw 1.5 lc 2",
                            "points pt 6 ps 0.8 lc 2"})
    EXPECT_NE(gp.find(style), std::string::npos) << style << "\n" << gp;
  EXPECT_NE(safe.find("points pt 7 ps 0.8 lc 1"), std::string::npos) << safe;
  EXPECT_NE(safe.find("points pt 6 ps 0.8 lc 2"), std::string::npos) << safe;
  EXPECT_EQ(safe.find("lines lw 1.5"), std::string::npos) << safe;
  const auto drawn = curves(adrcsm_test::read_file(out / "bs-band.data.csv"));
  const auto drawn_safe = curves(adrcsm_test::read_file(out / "bs-band-safe.data.csv"));
  const auto csv = out / "band-vs-T.csv";
  for (const std::string law : {"CRL", "PRL"}) {
    EXPECT_EQ(drawn.at(law + " computed"), column(csv, law + "-computed")) << law;
    EXPECT_EQ(drawn.at(law + " simulated"), column(csv, law + "-simulated")) << law;
    EXPECT_EQ(drawn_safe.at(law + "-safe simulated"), column(csv, law + "-safe-simulated")) << law;
  }
  // The computed and simulated bands differ, so a curve read from the other column shows.
  EXPECT_NE(column(csv, "CRL-computed"), column(csv, "CRL-simulated"));
}

}  // namespace

namespace {

// The reproduction's band study (table2-sine-sampled-safe: every law of Table 1 as published
// and capped, seven sample times from 0.1 to 10 ms): the loop's zoh map predicts the band
// the run settles into to 2 % wherever it computes one, and 0 (the surface) for every
// sampled-safe law, whose runs keep only the residue of the nonlinear plant (below 2e-4).
// Its runs are cut from 10 s to 4 s, the steady window kept at the last 2 s: each simulated
// band is then within 0.12 % of the 10-s run's (compare the two band-study.csv files of
// `adrcsm run` with and without --set simulation.duration=4), and within 1.5 % of the map's.
TEST(BandStudy, TheZohMapPredictsTheReproductionsSimulatedBandsToTwoPercent) {
  const auto sc = adrcsm::scenario::load(
      std::filesystem::path(ADRCSM_TEST_SCENARIOS) / "table2-sine-sampled-safe.toml",
      {"simulation.duration=4"});
  const auto rows = adrcsm::run::band_study(sc);
  ASSERT_EQ(rows.size(), sc.controllers.size() * sc.band_study.size());
  int compared = 0;
  for (const auto& r : rows) {
    SCOPED_TRACE(r.controller + " at T = " + std::to_string(r.sample_time));
    ASSERT_TRUE(r.completed);
    ASSERT_TRUE(std::isfinite(r.computed)) << r.settling;
    const bool safe = r.controller.size() > 5 && r.controller.ends_with("-safe");
    if (r.computed > 0) {
      EXPECT_FALSE(safe);
      EXPECT_NEAR(r.simulated, r.computed, 0.02 * r.computed);
      ++compared;
    } else {
      EXPECT_EQ(r.settling, "surface");
      EXPECT_LT(r.simulated, 2e-4);
    }
  }
  EXPECT_EQ(compared, 5 * 7) << "CRL, PRL, ERL, BRL and Gao at every T";
}

}  // namespace

namespace {

// The noise study: every controller again at each sd of the rate noise, the rule resolved
// for each; its sd = 0 row is the scenario run without the rate noise, metric for metric.
const std::string kNoiseStudy =
    "name = \"ns\"\n" +
    adrcsm_test::nominal_tables("0.5", "signal = \"sine\"\n",
                                adrcsm_test::encoder_and_noisy_rate("1e-3")) +
    "[metrics]\nsteady_window = 0.2\n[noise_study]\ny_dot_noise = [0.0, 1e-4]\n" +
    adrcsm_test::kSprlAndSafeBrl;

TEST(NoiseStudy, RunsEveryControllerAtEveryLevelWithTheRuleResolvedForIt) {
  TempDir dir;
  const auto file = dir.write("ns.toml", kNoiseStudy);
  const auto sc = adrcsm::scenario::load(file);
  const auto rows = adrcsm::run::noise_study(sc);
  ASSERT_EQ(rows.size(), 4u);
  const auto quiet = adrcsm::scenario::load(file, {"sensor.y_dot.noise=0"});
  const auto runs = adrcsm::run::simulate_scenario(quiet, nullptr, 1, true);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& r = rows[i];
    ASSERT_EQ(r.y_dot_noise, 0.0);
    EXPECT_EQ(r.controller, runs[i].name);
    for (const char* m : adrcsm::run::kNoiseStudyMetrics) {
      const double a = adrcsm::report::metric_value(r.metrics, m),
                   b = adrcsm::report::metric_value(runs[i].channels[0].metrics, m);
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << m << ": " << a << " vs " << b;
    }
  }
  // The layer follows the noise: half the encoder's step in s, then 3 sd more.
  const double half_step = 30 * 2 * std::acos(-1.0) / 131072 / 2;
  EXPECT_EQ(
      rows[1].sampled, "sampled-safe, kappa = 150, layer = " + [&] {
        std::string s;
        adrcsm::report::append_number(s, half_step);
        return s;
      }());
  EXPECT_NE(rows[3].sampled, rows[1].sampled);
  EXPECT_GT(rows[3].metrics.tv_u, rows[1].metrics.tv_u) << "noise adds variation";
}

TEST(NoiseStudy, IsRefusedInContinuousTimeAndWithARepeatedLevel) {
  TempDir dir;
  const auto file = dir.write("ns.toml", kNoiseStudy);
  for (const auto& [set, message] : std::vector<std::pair<std::string, std::string>>{
           {"noise_study.y_dot_noise=[0.0, 0.0]", "noise_study.y_dot_noise: 0 is given twice"},
           {"sensor.y_dot.source=\"difference\"",
            "varies the noise of a measured rate: sensor.y_dot.source is \"difference\""}}) {
    try {
      (void)adrcsm::scenario::load(file, {set});
      ADD_FAILURE() << set;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

}  // namespace
