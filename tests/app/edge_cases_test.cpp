// Edge cases of the command found in review: each once accepted or mis-computed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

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
using adrcsm_test::run_command;
using adrcsm_test::TempDir;

// `adrcsm ARGS...` killed after 20 s (exit 124): a hang fails the test instead of stalling
// it; ctest's TIMEOUT on this executable (tests/app/CMakeLists.txt) is the second guard.
CliResult run_cli_bounded(const std::vector<std::string>& args) {
  std::vector<std::string> words{"timeout", "20", ADRCSM_CLI};
  words.insert(words.end(), args.begin(), args.end());
  return run_command(words);
}

// The number after "KEY": in a one-line JSON object.
double json_number(const std::string& out, const std::string& key) {
  const auto pos = out.find("\"" + key + "\":");
  EXPECT_NE(pos, std::string::npos) << out;
  return pos == std::string::npos ? NAN : std::strtod(out.c_str() + pos + key.size() + 3, nullptr);
}

const std::string kS0Range =
    "0 or a finite normal number, |x| >= 2.2250738585072014e-308 (subnormals are rejected)";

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

TEST_F(Edge, ReachingTimeNearTheSmallestNormalNumbersEnds) {
  // These once never ended: CRL's crossing time 1e-309 is subnormal and the bisection's
  // stop hi - lo <= 1e-15 hi was never met; PRL and BRL took steps that did not move s
  // (the absolute tolerance 1e-300 was as large as s0).
  struct Case {
    std::vector<std::string> law;
    double analytic;
  };
  const double s0 = 1e-299;
  const std::vector<Case> cases{
      {{"--law", "crl", "--epsilon", "1e10"},
       adrcsm::Crl<double>({.epsilon = 1e10}).reaching_time(s0).seconds},
      {{"--law", "prl", "--epsilon", "5", "--alpha", "0.5"},
       adrcsm::Prl<double>({.epsilon = 5.0, .alpha = 0.5}).reaching_time(s0).seconds},
      {{"--law", "brl", "--epsilon", "5", "--a", "0.5"},
       adrcsm::Brl<double>({.epsilon = 5.0, .a = 0.5}).reaching_time(s0).seconds}};
  for (const Case& c : cases) {
    for (const char* s0_text : {"1e-299", "-1e-299"}) {
      std::vector<std::string> args{"reaching-time", "--s0", s0_text, "--json"};
      args.insert(args.end(), c.law.begin(), c.law.end());
      const CliResult r = run_cli_bounded(args);
      ASSERT_EQ(r.code, 0) << c.law[1] << " s0 = " << s0_text << ": " << r.err;
      EXPECT_NEAR(json_number(r.out, "numeric"), c.analytic, 1e-9 * c.analytic)
          << c.law[1] << " s0 = " << s0_text << ": " << r.out;
    }
    // The smallest s0 accepted: s passes through the subnormals on its way to 0, where no
    // relative accuracy is left; the integration must end, reached or not.
    std::vector<std::string> args{"reaching-time", "--s0", "2.2250738585072014e-308", "--json"};
    args.insert(args.end(), c.law.begin(), c.law.end());
    const CliResult r = run_cli_bounded(args);
    EXPECT_EQ(r.code, 0) << c.law[1] << ": " << r.err;
  }
  // A [reaching] scenario integrates the same way, then samples s(t).
  const std::string f = write("r.toml", R"(name = "r"
[reaching]
s0 = 1e-299
duration = 0.5
laws = [{ name = "PRL", type = "prl", epsilon = 5.0, alpha = 0.5 },
        { name = "BRL", type = "brl", epsilon = 5.0, a = 0.5 }]
)");
  const CliResult run = run_cli_bounded({"run", f, "-q", "--no-figures", "-o", path("out")});
  EXPECT_EQ(run.code, 0) << run.err;
}

TEST_F(Edge, ReachingTimeRejectsANonFiniteOrSubnormalS0) {
  // nan and inf once printed "numeric": null and exited 0; 1e-320 never ended.
  for (const char* s0 : {"nan", "inf", "-inf", "1e-320", "-5e-324"}) {
    const CliResult r = run_cli_bounded({"reaching-time", "--law", "crl", "--s0", s0, "--json"});
    EXPECT_EQ(r.code, 2) << s0;
    EXPECT_EQ(r.out, "") << s0;
    EXPECT_EQ(r.err, std::string("reaching-time: --s0 = ") + s0 + " is outside the allowed range " +
                         kS0Range + "\n");
  }
  // 0 is allowed: reached at once.
  const CliResult zero = run_cli_bounded({"reaching-time", "--law", "crl", "--s0", "0", "--json"});
  EXPECT_EQ(zero.code, 0) << zero.err;
  EXPECT_EQ(json_number(zero.out, "numeric"), 0.0) << zero.out;
}

// A decimal too small for a double read as 0 without a word: --s0 1e-400 gave "0 s".
TEST_F(Edge, NumericFlagsRejectADecimalThatUnderflowsToZero) {
  const std::string allowed =
      " is out of range; allowed: 0 or a number of magnitude at least 4.9406564584124654e-324 "
      "(it would read as 0)";
  struct Case {
    std::vector<std::string> args;
    std::string flag, value;
  };
  for (const Case& c : std::vector<Case>{
           {{"reaching-time", "--law", "crl", "--s0", "1e-400"}, "--s0", "1e-400"},
           {{"reaching-time", "--law", "crl", "--s0", "-3e-330", "--json"}, "--s0", "-3e-330"},
           {{"band", "--law", "crl", "--disturbance", "1e-400"}, "--disturbance", "1e-400"},
           {{"band", "--law", "crl", "--s0", "2e-999"}, "--s0", "2e-999"},
           {{"band", "--law", "crl", "--sample-time", "1e-400"}, "--sample-time", "1e-400"},
       }) {
    const CliResult r = run_cli_bounded(c.args);
    EXPECT_EQ(r.code, 2) << c.value;
    EXPECT_EQ(r.out, "") << c.value;
    EXPECT_NE(r.err.find(c.flag + ": " + c.value + allowed), std::string::npos) << r.err;
  }
  // A law's flag: the same range, in the command's own error line.
  const CliResult eps = run_cli_bounded({"reaching-time", "--law", "crl", "--epsilon", "1e-400"});
  EXPECT_EQ(eps.code, 2);
  EXPECT_EQ(eps.err, "reaching-time: --epsilon = 1e-400" + allowed + "\n");
  const CliResult big = run_cli_bounded({"band", "--law", "crl", "--epsilon", "1e400"});
  EXPECT_EQ(big.code, 2);
  EXPECT_EQ(big.err,
            "band: --epsilon = 1e400 is out of range; allowed: a number of magnitude at most "
            "1.7976931348623157e+308\n");
  // 0 written as 0 stays 0: reached at once.
  const CliResult zero =
      run_cli_bounded({"reaching-time", "--law", "crl", "--s0", "0e-400", "--json"});
  EXPECT_EQ(zero.code, 0) << zero.err;
  EXPECT_EQ(json_number(zero.out, "numeric"), 0.0) << zero.out;
}

// SPRL and DHRL are linear near 0 (s decays like exp(-k t)): s never reaches 0, from any s0.
// From a tiny s0 the integration ran s through the subnormals to 0 and reported a finite
// "numeric" time (SPRL from 1e-300: 7.75 s).
TEST_F(Edge, AsymptoticLawsFromATinyS0HaveNoNumericReachingTime) {
  for (const char* law : {"sprl", "dhrl"})
    for (const char* s0 : {"1e-300", "-1e-300", "2.3e-308"}) {
      const CliResult j = run_cli_bounded({"reaching-time", "--law", law, "--s0", s0, "--json"});
      EXPECT_EQ(j.code, 0) << j.err;
      EXPECT_NE(j.out.find("\"numeric\":null"), std::string::npos)
          << law << " " << s0 << ": " << j.out;
      EXPECT_NE(j.out.find("\"kind\":\"asymptotic\""), std::string::npos) << j.out;
      const CliResult t = run_cli_bounded({"reaching-time", "--law", law, "--s0", s0});
      EXPECT_EQ(t.code, 0) << t.err;
      EXPECT_NE(t.out.find("numeric:      s = 0 not reached"), std::string::npos) << t.out;
    }
}

TEST_F(Edge, ReachingScenarioRejectsANonFiniteOrSubnormalS0) {
  for (const char* s0 : {"nan", "inf", "-inf", "1e-320"}) {
    const std::string f = write("r.toml", std::string("name = \"r\"\n[reaching]\ns0 = ") + s0 +
                                              "\nduration = 0.5\nlaws = [{ name = \"PRL\", "
                                              "type = \"prl\", epsilon = 5.0, alpha = 0.5 }]\n");
    const std::string expected =
        f + ":3: reaching.s0: " + s0 + " is outside the allowed range " + kS0Range + "\n";
    const CliResult check = run_cli_bounded({"check", f});
    EXPECT_EQ(check.code, 2) << s0;
    EXPECT_EQ(check.err, expected);
    // run once never ended for 1e-320.
    const CliResult run = run_cli_bounded({"run", f, "-q", "--no-figures", "-o", path("out")});
    EXPECT_EQ(run.code, 2) << s0;
    EXPECT_EQ(run.err, expected);
  }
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
  // A plant so stiff that no allowed substeps is enough: the advice is a shorter sample
  // time, and that sample time is accepted with the largest substeps.
  const std::string stiff = "plant.friction_smoothing_4=1e-12";
  const CliResult r2 = run_cli({"check", f, "--set", stiff});
  EXPECT_EQ(r2.code, 2);
  const std::string e2 = r2.err;
  const std::string advice = "no substeps up to 10000 is enough: use sample_time <= ";
  const auto at = e2.find(advice);
  ASSERT_NE(at, std::string::npos) << e2;
  EXPECT_EQ(e2.find("use substeps >="), std::string::npos) << e2;
  const auto from = at + advice.size();
  const std::string T = e2.substr(from, e2.find(" s", from) - from);
  EXPECT_EQ(run_cli({"check", f, "--set", stiff, "--set", "simulation.sample_time=" + T, "--set",
                     "simulation.substeps=10000", "--set", "simulation.duration=1"})
                .code,
            0)
      << T;
}

}  // namespace
