// The band study of a scenario ([band_study]): its CSVs and its two figures, drawn through the
// runner library in-process.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "run/run.hpp"
#include "scenario/scenario.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

namespace {

using adrcsm_test::TempDir;

// CRL as published and sampled-safe on the nominal plant, two sample times.
constexpr const char* kBandStudy = R"(name = "bs"
[simulation]
duration = 0.5
sample_time = 0.001
[plant]
model = "paper-nominal"
[reference]
signal = "step"
value = 1.0
[metrics]
steady_window = 0.2
[band_study]
sample_times = [1e-3, 2e-3]
[[controller]]
name = "CRL"
c1 = 10.0
law = { type = "crl", epsilon = 30.0 }
observer = { type = "model" }
[[controller]]
name = "CRL-safe"
c1 = 10.0
law = { type = "crl", epsilon = 30.0, sampled_safe = true }
observer = { type = "model" }
)";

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
  // The laws as published: a computed line and simulated points per controller, each curve
  // from its own column and in its own style; the sampled-safe figure: simulated points.
  const std::string gp = adrcsm_test::read_file(dir / "out" / "bs-band.gp");
  EXPECT_NE(gp.find("lines lw 1.5 lc 1"), std::string::npos) << gp;
  EXPECT_NE(gp.find("points pt 7 ps 0.8 lc 1"), std::string::npos) << gp;
  const std::string safe = adrcsm_test::read_file(dir / "out" / "bs-band-safe.gp");
  EXPECT_NE(safe.find("points pt 7 ps 0.8 lc 1"), std::string::npos) << safe;
  EXPECT_EQ(safe.find("lines lw 1.5"), std::string::npos) << safe;
}

}  // namespace
