// Edge cases of the command found in review: each once accepted or mis-computed.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "adrcsm/reaching_laws.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using adrcsm_test::read_file;
using adrcsm_test::TempDir;

struct Result {
  int code;
  std::string out, err;
};

class Edge : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) const {
    return dir_.write(name, text).string();
  }
  Result run(const std::string& args) const {
    const std::string cmd = std::string(ADRCSM_CLI) + " " + args + " >" + (dir_ / "o").string() +
                            " 2>" + (dir_ / "e").string();
    const int status = std::system(cmd.c_str());
    return {WEXITSTATUS(status), read_file(dir_ / "o"), read_file(dir_ / "e")};
  }
  TempDir dir_;
};

const char* kBase = R"(name = "base"
[simulation]
duration = 1.0
sample_time = 0.001
[plant]
model = "paper-nominal"
[reference]
signal = "sine"
[[controller]]
name = "BRL"
c1 = 10.0
law = { type = "brl", epsilon = 30.0, a = 0.5 }
observer = { type = "model" }
)";

TEST_F(Edge, ReachingCsvStartsAtS0) {
  const std::string f = write("r.toml", R"(name = "r"
[reaching]
s0 = 3.0
duration = 0.5
laws = [{ name = "BRL", type = "brl", epsilon = 5.0, a = 0.5 }]
)");
  ASSERT_EQ(run("run " + f + " -q --no-figures -o " + (dir_ / "out").string()).code, 0);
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
    const Result r = run("reaching-time --law brl --epsilon 5 --a 0.5 --s0 " +
                         (std::ostringstream() << s0).str() + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const double analytic =
        adrcsm::Brl<double>({.epsilon = 5.0, .a = 0.5}).reaching_time(s0).seconds;
    const auto pos = r.out.find("\"numeric\":");
    ASSERT_NE(pos, std::string::npos) << r.out;
    const double numeric = std::strtod(r.out.c_str() + pos + 10, nullptr);
    EXPECT_NEAR(numeric, analytic, 1e-9 * analytic) << "s0 = " << s0;
  }
  // sinh(1000) overflows: no reaching time, not a spurious one.
  const Result r = run("reaching-time --law dhrl --s0 1000 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"numeric\":null"), std::string::npos) << r.out;
  const Result big = run("reaching-time --law dhrl --k1 1e15 --s0 6 --json");
  EXPECT_NE(big.out.find("\"numeric\":null"), std::string::npos) << big.out;
}

TEST_F(Edge, GridEndPointIsExactlyTheGivenStop) {
  const std::string f = write("b.toml", kBase);
  const Result r = run("sweep " + f +
                       " --set simulation.duration=0.9 --grid metrics.steady_window=0.3:0.9:3 -q "
                       "--no-figures -o " +
                       (dir_ / "sw").string());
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
  const Result r = run("check " + f);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(f + ":5: reaching.sample_time: duration / sample_time = 2e+12 samples "
                           "exceeds the limit 1e+07 of a [reaching] scenario"),
            std::string::npos)
      << r.err;
}

TEST_F(Edge, MetricsWindowAfterTheLastSampleIsRejected) {
  const std::string f =
      write("w.toml", std::string(kBase) + "[metrics]\nsteady_window = 1.0\nwindow = [5.0, 8.0]\n");
  const Result r = run("check " + f);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("metrics.window: starts at 5 s, after the last sample at 0.999 s"),
            std::string::npos)
      << r.err;
}

TEST_F(Edge, ExpressionReferenceDefinedOnlyForPositiveTimeRuns) {
  const std::string f = write("b.toml", kBase);
  const Result r = run("run " + f +
                       " --set reference.signal=expression --set 'reference.xd=\"sqrt(t+0.01)\"' "
                       "-q --no-figures -o " +
                       (dir_ / "x").string());
  EXPECT_EQ(r.code, 0) << r.err;
  const Result s = run("run " + f +
                       " --set reference.signal=expression --set 'reference.xd=\"t*sqrt(t)\"' -q "
                       "--no-figures -o " +
                       (dir_ / "y").string());
  EXPECT_EQ(s.code, 0) << s.err;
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
  const Result r = run("check " + f);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(f + ":5: simulation.substeps: the RK4 step sample_time / substeps = 0.001 s "
                           "exceeds the plant's stable step"),
            std::string::npos)
      << r.err;
  // The suggested substeps is enough.
  const auto pos = r.err.find("use substeps >= ");
  ASSERT_NE(pos, std::string::npos);
  const long n = std::strtol(r.err.c_str() + pos + 16, nullptr, 10);
  EXPECT_EQ(run("check " + f + " --set simulation.substeps=" + std::to_string(n)).code, 0);
  EXPECT_EQ(run("check " + f + " --set simulation.substeps=" + std::to_string(n - 1)).code, 2);
}

}  // namespace
