// Edge cases of the command found in review: each once accepted or mis-computed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include "adrcsm/reaching_laws.hpp"
#include "support/cli.hpp"
#include "support/files.hpp"
#include "support/scenarios.hpp"
#include "support/temp_dir.hpp"

namespace {

using adrcsm_test::CliResult;
using adrcsm_test::kNominalBrl;
using adrcsm_test::read_file;
using adrcsm_test::run_cli;
using adrcsm_test::TempDir;

class Edge : public ::testing::Test {
 protected:
  // Writes `text` to the file `name` in the test's directory and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    return dir_.write(name, text).string();
  }
  // The path of `name` in the test's directory.
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // Expects `adrcsm check FILE` to exit 2 with `expected` on stderr; returns its stderr.
  static std::string check_fails_with(const std::string& file, const std::string& expected) {
    const CliResult r = run_cli({"check", file});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    return r.err;
  }
  TempDir dir_;
};

TEST_F(Edge, ReachingCsvStartsAtS0) {
  const std::string f = write("r.toml", R"(name = "r"
[reaching]
s0 = 3.0
duration = 0.5
laws = [{ name = "BRL", type = "brl", epsilon = 5.0, a = 0.5 }]
)");
  ASSERT_EQ(run_cli({"run", f, "-q", "--no-figures", "-o", path("out")}).code, 0);
  std::istringstream csv(read_file(dir_ / "out" / "reaching.csv"));
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_EQ(header, "t,BRL");
  EXPECT_EQ(first, "0,3");
}

TEST_F(Edge, NumericReachingTimeIsRelativeForTinyS0AndNullOnOverflow) {
  // BRL below 2a: t_r = (1/eps) int_0^v0 sin v/(sin v + v) dv, ~ v0 / (2 eps) for tiny s0.
  for (double s0 : {1e-20, 1e-16, 1e-8}) {
    const CliResult r = run_cli({"reaching-time", "--law", "brl", "--epsilon", "5", "--a", "0.5",
                                 "--s0", (std::ostringstream() << s0).str(), "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    const double analytic =
        adrcsm::Brl<double>({.epsilon = 5.0, .a = 0.5}).reaching_time(s0).seconds;
    const auto pos = r.out.find("\"numeric\":");
    ASSERT_NE(pos, std::string::npos) << r.out;
    const double numeric = std::strtod(r.out.c_str() + pos + 10, nullptr);
    EXPECT_NEAR(numeric, analytic, 1e-9 * analytic) << "s0 = " << s0;
  }
  // sinh(1000) overflows: no reaching time, not a spurious one.
  const CliResult r = run_cli({"reaching-time", "--law", "dhrl", "--s0", "1000", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"numeric\":null"), std::string::npos) << r.out;
  const CliResult big =
      run_cli({"reaching-time", "--law", "dhrl", "--k1", "1e15", "--s0", "6", "--json"});
  EXPECT_NE(big.out.find("\"numeric\":null"), std::string::npos) << big.out;
}

TEST_F(Edge, GridEndPointIsExactlyTheGivenStop) {
  const std::string f = write("b.toml", kNominalBrl);
  const CliResult r =
      run_cli({"sweep", f, "--set", "simulation.duration=0.9", "--grid",
               "metrics.steady_window=0.3:0.9:3", "-q", "--no-figures", "-o", path("sw")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(read_file(dir_ / "sw" / "sweep.csv").find("\n2,0.9,"), std::string::npos);
}

TEST_F(Edge, ReachingSampleCountIsLimited) {
  const std::string f = write("r.toml", R"(name = "r"
[reaching]
s0 = 3.0
duration = 2.0
sample_time = 1e-12
laws = [{ name = "BRL", type = "brl" }]
)");
  check_fails_with(f, f + ":5: reaching.sample_time: duration / sample_time = 2e+12 samples "
                          "exceeds the limit 1e+07 of a [reaching] scenario");
}

TEST_F(Edge, MetricsWindowAfterTheLastSampleIsRejected) {
  const std::string f =
      write("w.toml", kNominalBrl + "[metrics]\nsteady_window = 1.0\nwindow = [5.0, 8.0]\n");
  check_fails_with(f, "metrics.window: starts at 5 s, after the last sample at 0.999 s");
}

TEST_F(Edge, ExpressionReferenceDefinedOnlyForPositiveTimeRuns) {
  const std::string f = write("b.toml", kNominalBrl);
  for (const auto& [xd, out] : {std::pair{"sqrt(t+0.01)", "x"}, std::pair{"t*sqrt(t)", "y"}}) {
    const CliResult r = run_cli({"run", f, "--set", "reference.signal=expression", "--set",
                                 std::string("reference.xd=\"") + xd + "\"", "-q", "--no-figures",
                                 "-o", path(out)});
    EXPECT_EQ(r.code, 0) << xd << ": " << r.err;
  }
}

TEST_F(Edge, JointPairStepAboveItsStabilityLimitIsRejected) {
  const std::string f = write("j.toml", R"(name = "j"
[simulation]
duration = 1.0
sample_time = 0.001
substeps = 1
[plant]
model = "joint-pair"
friction_smoothing_4 = 0.0005
[reference]
signal = "sine"
[[controller]]
name = "BRL"
c1 = 10.0
law = { type = "brl", epsilon = 30.0, a = 0.5 }
)");
  const std::string err =
      check_fails_with(f, f + ":5: simulation.substeps: the RK4 step sample_time / substeps = "
                              "0.001 s exceeds the plant's stable step");
  // The suggested substeps is enough.
  const auto pos = err.find("use substeps >= ");
  ASSERT_NE(pos, std::string::npos);
  const long n = std::strtol(err.c_str() + pos + 16, nullptr, 10);
  EXPECT_EQ(run_cli({"check", f, "--set", "simulation.substeps=" + std::to_string(n)}).code, 0);
  EXPECT_EQ(run_cli({"check", f, "--set", "simulation.substeps=" + std::to_string(n - 1)}).code, 2);
}

}  // namespace
