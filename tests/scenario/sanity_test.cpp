// Sampling sanity: each criterion warns exactly past its bound, with the numbers.
#include "scenario/sanity.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/scenarios.hpp"
#include "support/temp_dir.hpp"

namespace adrcsm::scenario {
namespace {

// The warnings of kNominalSineTables (T = 1 ms, 1 s) with one controller "C" whose table
// lines are `controller`, after `sets`.
std::vector<SamplingWarning> warnings_of(const std::string& controller,
                                         const std::vector<std::string>& sets = {}) {
  adrcsm_test::TempDir dir;
  const auto file = dir.write("s.toml", "name = \"s\"\n" + adrcsm_test::kNominalSineTables +
                                            "\n[[controller]]\nname = \"C\"\n" + controller);
  return sampling_warnings(load(file, sets));
}

std::vector<std::string> keys(const std::vector<SamplingWarning>& ws) {
  std::vector<std::string> out;
  for (const auto& w : ws) out.push_back(w.key);
  return out;
}

const std::string kLaw = "law = { type = \"crl\", epsilon = 5 }\n";
using Keys = std::vector<std::string>;

TEST(SamplingWarnings, ForwardEulerObserversWarnFromTheirStabilityLimitOn) {
  // RESO and LESO: omega0 T < 2, i.e. omega0 < 2000 rad/s at T = 1 ms.
  for (const char* type : {"reso", "leso"}) {
    const std::string obs = std::string("observer = { type = \"") + type + "\", omega0 = ";
    EXPECT_EQ(keys(warnings_of("c1 = 10\n" + kLaw + obs + "1999 }\n")), Keys{}) << type;
    const auto at = warnings_of("c1 = 10\n" + kLaw + obs + "2000 }\n");
    ASSERT_EQ(keys(at), Keys{"controller.C.observer"}) << type;
    EXPECT_EQ(at[0].text, std::string("forward Euler ") + type +
                              " is unstable at simulation.sample_time = 0.001 s: its step is "
                              "stable below 0.001 s (docs/simulation.md); use method = \"zoh\" "
                              "or a shorter sample time");
    EXPECT_EQ(keys(warnings_of("c1 = 10\n" + kLaw + obs + "5000, method = \"zoh\" }\n")), Keys{})
        << type << ": the exact step is stable at any sample time";
  }
  // USDE: T / k < 2, i.e. k > 0.5 ms.
  EXPECT_EQ(keys(warnings_of("c1 = 10\n" + kLaw + "observer = { type = \"usde\", k = 6e-4 }\n")),
            Keys{});
  EXPECT_EQ(keys(warnings_of("c1 = 10\n" + kLaw + "observer = { type = \"usde\", k = 5e-4 }\n")),
            Keys{"controller.C.observer"});
}

TEST(SamplingWarnings, AnActuatorLagShorterThanTheSampleTimeWarns) {
  // The lag's RK4 step needs T / substeps <= 2.5 tau: 4 substeps at tau = 0.4 ms.
  const std::string lag = "c1 = 10\n" + kLaw + "[actuator]\ntime_constant = ";
  EXPECT_EQ(keys(warnings_of(lag + "1e-3\n")), Keys{});
  const auto at = warnings_of(lag + "4e-4\n", {"simulation.substeps=4"});
  ASSERT_EQ(keys(at), Keys{"actuator.time_constant"});
  EXPECT_EQ(at[0].text,
            "0.0004 s is shorter than simulation.sample_time = 0.001 s: the lag settles within one "
            "sample, so it hardly shapes the held command; is this the time constant meant?");
}

TEST(SamplingWarnings, GaoWarnsFromQTimesTheSampleTimeOne) {
  const std::string gao = "law = { type = \"gao\", epsilon = 5, q = ";
  EXPECT_EQ(keys(warnings_of("c1 = 10\n" + gao + "999 }\n")), Keys{});
  const auto at = warnings_of("c1 = 10\n" + gao + "1000 }\n");
  ASSERT_EQ(keys(at), Keys{"controller.C.law.q"});
  EXPECT_EQ(at[0].text, "q * sample_time = 1 is not below 1: Gao's law needs 1 - q T > 0");
}

TEST(SamplingWarnings, ALawWhoseSampledMapDivergesWarnsUnlessSampledSafe) {
  // s0 = c1 (xd - x1) + (xd' - x1') = 1 on the sine; T (k1 a + k2 b) = 2.5 > 2 near 0, and
  // one sample from s0 = 1 lands at about -36, where sinh(5 s) overflows.
  const std::string dhrl = "law = { type = \"dhrl\", k1 = 1, k2 = 500, a = 1, b = 5";
  const auto at = warnings_of("c1 = 10\n" + dhrl + " }\n");
  ASSERT_EQ(keys(at), Keys{"controller.C.law"});
  EXPECT_EQ(
      at[0].text,
      "the loop's sampled map of s (zero-order hold, c1 = 10) from s0 = 1 diverges at "
      "sample_time = 0.001 s (each sample overshoots the surface by more than it started); set "
      "sampled_safe = true in the law or shorten the sample time (`adrcsm band`)");
  EXPECT_EQ(keys(warnings_of("c1 = 10\n" + dhrl + ", sampled_safe = true }\n")), Keys{});
  EXPECT_EQ(keys(warnings_of("c1 = 10\n" + dhrl + ", discretization = \"implicit\" }\n")), Keys{});
  EXPECT_EQ(keys(warnings_of("c1 = 10\n" + dhrl + " }\n", {"simulation.sample_time=1e-5"})),
            Keys{});
}

TEST(SamplingWarnings, SampledSafeHasNoEffectInContinuousTime) {
  const std::string safe = "law = { type = \"brl\", epsilon = 30, a = 0.5, sampled_safe = true }\n";
  EXPECT_EQ(keys(warnings_of("c1 = 10\n" + safe)), Keys{});
  const auto at = warnings_of("c1 = 10\n" + safe, {"simulation.mode=continuous"});
  ASSERT_EQ(keys(at), Keys{"controller.C.law.sampled_safe"});
  EXPECT_EQ(at[0].text,
            "has no effect with simulation.mode = \"continuous\": the sampled form acts over a "
            "held sample, and a continuous-time law is the law itself");
}

TEST(SamplingWarnings, C1TimesTheSampleTimeWarnsFromOne) {
  EXPECT_EQ(keys(warnings_of("c1 = 999\n" + kLaw)), Keys{});
  const auto at = warnings_of("c1 = 1000\n" + kLaw);
  ASSERT_EQ(keys(at), Keys{"controller.C.c1"});
  EXPECT_EQ(at[0].text,
            "c1 * sample_time = 1 is not below 1: the surface's time constant 1 / c1 = 0.001 s "
            "is shorter than a sample");
}

TEST(SamplingWarnings, ASampleTimeNotBelowTheDurationWarns) {
  EXPECT_EQ(keys(warnings_of("c1 = 0.1\n" + kLaw, {"simulation.sample_time=0.999"})), Keys{});
  const auto at = warnings_of("c1 = 0.1\n" + kLaw, {"simulation.sample_time=1"});
  ASSERT_EQ(keys(at), Keys{"simulation.sample_time"});
  EXPECT_EQ(at[0].text, "1 s is not below simulation.duration = 1 s: the run has 1 sample");
}

TEST(SamplingWarnings, ContinuousModeHasNoDiscreteTimeCriteria) {
  EXPECT_EQ(keys(warnings_of("c1 = 5000\n" + kLaw, {"simulation.mode=continuous"})), Keys{});
}

TEST(SamplingWarnings, CheckAndRunPrintThemAndStrictMakesThemErrors) {
  adrcsm_test::TempDir dir;
  dir.write("s.toml", "name = \"s\"\n" + adrcsm_test::kNominalSineTables +
                          "\n[[controller]]\nname = \"C\"\nc1 = 1000\n" + kLaw);
  const std::string line =
      "s.toml: warning: controller.C.c1: c1 * sample_time = 1 is not below 1: the surface's "
      "time constant 1 / c1 = 0.001 s is shorter than a sample\n";
  const auto check = adrcsm_test::run_cli({"check", "s.toml"}, dir.path());
  EXPECT_EQ(check.code, 0);
  EXPECT_EQ(check.err, line);
  const auto run = adrcsm_test::run_cli({"-q", "run", "s.toml", "--no-figures"}, dir.path());
  EXPECT_EQ(run.err, line);
  const auto strict = adrcsm_test::run_cli({"check", "s.toml", "--strict"}, dir.path());
  EXPECT_EQ(strict.code, 2);
  EXPECT_EQ(strict.err, "s.toml: error" + line.substr(line.find(": controller")));
  EXPECT_EQ(strict.out, "");
}

}  // namespace
}  // namespace adrcsm::scenario
