// adrcsm sweep, run as a user runs it: determinism across --jobs and MPI ranks, the grid
// and Monte Carlo semantics, and the error line each bad spec gets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "sim/random.hpp"
#include "support/cli.hpp"
#include "support/files.hpp"
#include "support/scenarios.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using adrcsm_test::CliResult;
using adrcsm_test::command_line;
using adrcsm_test::read_csv;
using adrcsm_test::read_file;
using adrcsm_test::run_cli;
using adrcsm_test::run_cli_with_file_limit;
using adrcsm_test::TempDir;
using Args = std::vector<std::string>;
using nlohmann::json;

json read_json(const fs::path& path) { return json::parse(read_file(path)); }

// The q-quantile of `v` by linear interpolation between order statistics (type 7), written
// here from its definition.
double type7(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double h = static_cast<double>(v.size() - 1) * q;
  const std::size_t i = static_cast<std::size_t>(h);
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (h - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

// The index of `name` in a CSV header.
std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return static_cast<std::size_t>(it - header.begin());
}

// A JSON statistic as a double: null is NaN.
double number(const json& j) { return j.is_null() ? std::nan("") : j.get<double>(); }

bool has_gnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

#ifdef ADRCSM_MPIRUN
// mpirun with two ranks of adrcsm (as root, oversubscribed): the words before its arguments.
Args mpirun_two_ranks() {
  return {"env",
          "OMPI_ALLOW_RUN_AS_ROOT=1",
          "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1",
          ADRCSM_MPIRUN,
          "-n",
          "2",
          "--oversubscribe",
          ADRCSM_CLI};
}
#endif

class Sweep : public ::testing::Test {
 protected:
  void SetUp() override { dir_.write("s.toml", adrcsm_test::kUnmatchedPair); }
  std::string scenario() const { return (dir_ / "s.toml").string(); }
  // The path of `name` in the test's directory.
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // `adrcsm sweep SCENARIO ARGS... MORE...`.
  Args sweep_args(const Args& args, const Args& more = {}) const {
    Args words{"sweep", scenario()};
    words.insert(words.end(), args.begin(), args.end());
    words.insert(words.end(), more.begin(), more.end());
    return words;
  }
  CliResult sweep(const Args& args, const Args& more = {}) const {
    return run_cli(sweep_args(args, more));
  }
  // Runs the sweep `args` once per --jobs count of `jobs`, each into its own folder
  // `tag`JOBS, and expects every file of `files` non-empty and the same bytes in all.
  void expect_same_for_any_jobs(const Args& args, const std::string& tag,
                                const std::vector<std::string>& jobs,
                                const std::vector<std::string>& files) const {
    for (const auto& j : jobs)
      ASSERT_EQ(sweep(args, {"-o", path(tag + j), "--jobs", j}).code, 0) << "--jobs " << j;
    for (const auto& f : files) {
      const std::string first = read_file(dir_ / (tag + jobs.front()) / f);
      EXPECT_FALSE(first.empty()) << f;
      for (const auto& j : jobs) EXPECT_EQ(first, read_file(dir_ / (tag + j) / f)) << f << " " << j;
    }
  }
  TempDir dir_;
};

TEST_F(Sweep, RowsAreByteIdenticalForAnyNumberOfJobs) {
  const Args grid = {"--grid",    "controller.BRL.law.epsilon=10:80:4",
                     "--grid",    "controller.BRL.observer.omega0=5:20:4",
                     "--samples", "2",
                     "--vary",    "plant.b=uniform(0.8,1.2)",
                     "--seed",    "11",
                     "-q",        "--no-figures"};
  expect_same_for_any_jobs(grid, "j", {"1", "2", "5"}, {"sweep.csv"});
  // 4 x 4 grid points, 2 draws each, 2 controllers: 64 rows plus the header.
  EXPECT_EQ(read_csv(dir_ / "j1" / "sweep.csv").size(), 65u);
}

TEST_F(Sweep, GridIsTheInclusiveProductWithTheFirstAxisSlowest) {
  ASSERT_EQ(sweep({"--grid", "controller.BRL.law.epsilon=10:40:4", "--grid",
                   "controller.BRL.c1=2:3:2", "-q", "--no-figures", "-o", path("g")})
                .code,
            0);
  // Both axes are BRL's keys: BRL alone runs, one row a run.
  const auto r = read_csv(dir_ / "g" / "sweep.csv");
  ASSERT_EQ(r.size(), 1u + 8u);
  EXPECT_EQ(r[0][1], "controller.BRL.law.epsilon");
  EXPECT_EQ(r[0][2], "controller.BRL.c1");
  const double eps[] = {10, 20, 30, 40}, c1[] = {2, 3};
  for (int run_index = 0; run_index < 8; ++run_index) {
    const auto& row = r[1 + run_index];
    EXPECT_EQ(std::stol(row[0]), run_index);
    EXPECT_DOUBLE_EQ(std::stod(row[1]), eps[run_index / 2]);
    EXPECT_DOUBLE_EQ(std::stod(row[2]), c1[run_index % 2]);
    EXPECT_EQ(row[3], "BRL");
  }
}

TEST_F(Sweep, MonteCarloDrawsAreSeededAndInRange) {
  const Args common = {"--samples", "200",         "--vary", "plant.b=uniform(0.8,1.2)",
                       "-q",        "--no-figures"};
  ASSERT_EQ(sweep(common, {"-o", path("a"), "--seed", "3"}).code, 0);
  ASSERT_EQ(sweep(common, {"-o", path("b"), "--seed", "3"}).code, 0);
  ASSERT_EQ(sweep(common, {"-o", path("c"), "--seed", "4"}).code, 0);
  EXPECT_EQ(read_file(dir_ / "a" / "sweep.csv"), read_file(dir_ / "b" / "sweep.csv"));
  EXPECT_NE(read_file(dir_ / "a" / "sweep.csv"), read_file(dir_ / "c" / "sweep.csv"));
  double sum = 0, lo = 2, hi = 0;
  const auto r = read_csv(dir_ / "a" / "sweep.csv");
  for (std::size_t i = 1; i < r.size(); i += 2) {
    const double b = std::stod(r[i][1]);
    sum += b, lo = std::min(lo, b), hi = std::max(hi, b);
  }
  EXPECT_GE(lo, 0.8);
  EXPECT_LT(hi, 1.2);
  // Mean of 200 uniform draws: within 4 standard errors (0.4 / sqrt(12 * 200)) of 1.
  EXPECT_NEAR(sum / 200.0, 1.0, 4 * 0.4 / std::sqrt(12.0 * 200.0));
}

TEST_F(Sweep, BadSpecsGetOneClearErrorLine) {
  struct Case {
    Args args;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{"--grid", "controller.BRL.law.epsilon=10:100"},
       "sweep: --grid controller.BRL.law.epsilon=10:100: expected KEY=START:STOP:COUNT"},
      {{"--grid", "controller.BRL.law.epsilon=10:100:2.5"},
       "sweep: --grid controller.BRL.law.epsilon=10:100:2.5: COUNT = 2.5 must be an integer in "
       "[1, 1000000]"},
      {{"--grid", "controller.BRL.law.epsilon=ten:100:3"},
       "sweep: --grid controller.BRL.law.epsilon=ten:100:3: START \"ten\" is not a finite number"},
      {{"--grid", "controller.BRL.law.epsilon=-10:10:3"},
       "sweep: run 0 (controller.BRL.law.epsilon = -10): --set controller.BRL.law.epsilon=-10: "
       "controller[0].law.epsilon: -10 is outside the allowed range (0, inf)"},
      {{"--grid", "controller.PID.c1=1:2:2"},
       "no controller named \"PID\"; the scenario has: BRL, CRL"},
      {{"--grid", "controller.BRL.law.epsilno=1:2:2"},
       "controller[0].law.epsilno: unknown key (did you mean \"epsilon\"?)"},
      {{"--samples", "3", "--vary", "plant.b=uniform(1.2,0.8)"},
       "sweep: --vary plant.b=uniform(1.2,0.8): uniform(A,B) needs A < B"},
      {{"--samples", "3", "--vary", "plant.b=normal(1,0)"},
       "sweep: --vary plant.b=normal(1,0): normal(MEAN,SD) needs SD > 0"},
      {{"--samples", "3", "--vary", "plant.b=gauss(1,0.1)"},
       "sweep: --vary plant.b=gauss(1,0.1): expected KEY=uniform(A,B) or KEY=normal(MEAN,SD)"},
      // 1e-400 and 1e400 said "is not a finite number".
      {{"--grid", "controller.BRL.law.epsilon=1e-400:100:3"},
       "sweep: --grid controller.BRL.law.epsilon=1e-400:100:3: START \"1e-400\" is out of "
       "range; allowed: 0 or a number of magnitude from 2.2250738585072014e-308 to "
       "1.7976931348623157e+308 (subnormals are rejected)"},
      {{"--samples", "3", "--vary", "plant.b=uniform(0.8,1e400)"},
       "sweep: --vary plant.b=uniform(0.8,1e400): second argument \"1e400\" is out of range"},
      // A key both swept and --set: the --set was silently overridden by every run.
      {{"--set", "controller.BRL.law.epsilon=50", "--grid", "controller[0].law.epsilon=10:100:3"},
       "sweep: --grid controller[0].law.epsilon=10:100:3: controller[0].law.epsilon is given by "
       "--set as well; a swept key takes the sweep's values"},
      {{"--vary", "plant.b=uniform(0.8,1.2)"}, "sweep: --vary needs --samples N with N >= 1"},
      {{}, "sweep: nothing to sweep"},
  };
  for (const auto& c : cases) {
    const CliResult r = sweep(c.args, {"-q", "-o", path("bad")});
    const std::string args = command_line(c.args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << args << "\n  got: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "sweep.csv"));
}

// The run count is the product of the --grid COUNTs and --samples, and one sweep may have at
// most 10^7 runs: a product past that (also one past 2^63, which wrapped to 0 runs and a crash,
// or to a negative count) is one error line before anything runs.
TEST_F(Sweep, RunCountsAboveTheLimitAreRejectedWithoutOverflow) {
  struct Case {
    std::string name;
    Args args;
    std::string expected;
  };
  Args many_axes;  // 64 axes of 2 points: 2^64 runs, 0 in a 64-bit product
  for (int i = 0; i < 64; ++i)
    many_axes.insert(many_axes.end(), {"--grid", "controller.BRL.c1=1:2:2"});
  const std::string million = "controller.BRL.c1=1:2:1000000";
  const std::vector<Case> cases = {
      {"64 axes of 2", many_axes,
       "sweep: more than 10000000 runs (2 x 2 x 2 x 2 x 2 x 2 x 2 x 2 x ... (64 factors): the "
       "--grid COUNTs), the limit of one sweep\n"},
      {"10^19 runs",
       {"--grid", million, "--grid", million, "--grid", million, "--grid",
        "controller.BRL.c1=1:2:10"},
       "sweep: more than 10000000 runs (1000000 x 1000000 x 1000000 x 10: the --grid COUNTs), the "
       "limit of one sweep\n"},
      {"just over the limit",
       {"--grid", "controller.BRL.c1=1:2:1000001"},
       "sweep: --grid controller.BRL.c1=1:2:1000001: COUNT = 1000001 must be an integer in [1, "
       "1000000]\n"},
      {"grid times samples",
       {"--grid", "controller.BRL.c1=1:2:1000", "--samples", "10001", "--vary",
        "plant.b=uniform(0.8,1.2)"},
       "sweep: more than 10000000 runs (1000 x 10001: the --grid COUNTs and --samples), the limit "
       "of one sweep\n"},
  };
  for (const auto& c : cases) {
    const CliResult r = sweep(c.args, {"-q", "-o", path("big")});
    EXPECT_EQ(r.code, 2) << c.name;
    EXPECT_EQ(r.err, c.expected) << c.name;
  }
  EXPECT_FALSE(fs::exists(dir_ / "big"));
  // --samples alone is bounded by the same limit.
  const CliResult r = sweep({"--samples", "10000001", "--vary", "plant.b=uniform(0.8,1.2)", "-q"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--samples: Value 10000001 not in range 1 to 10000000"), std::string::npos)
      << r.err;
}

// An error a swept value causes elsewhere in the file names the file's line, as check does
// for the same value: kUnmatchedPair's duration (0.5 s, line 3) is shorter than one sample
// of 2 s, which run 1 of this grid sets.
TEST_F(Sweep, ErrorsNameTheLineCheckNamesForTheSameValue) {
  const CliResult check = run_cli({"check", scenario(), "--set", "simulation.sample_time=2"});
  ASSERT_EQ(check.code, 2);
  EXPECT_EQ(check.err, scenario() + ":3: simulation.duration: shorter than one sample_time\n");
  const CliResult r = sweep({"--grid", "simulation.sample_time=1:2:2", "-q", "-o", path("o")});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "sweep: run 1 (simulation.sample_time = 2): " + check.err);
}

// A swept key no run reads would make every run the nominal one and look perfectly robust:
// each is refused, with a suggestion, before anything runs.
TEST_F(Sweep, KeysNoRunReadsAreRefusedBeforeAnyRun) {
  // kUnmatchedPair on an expression plant with the parameter TL.
  std::string text = adrcsm_test::kUnmatchedPair;
  text.replace(text.find("model = \"paper-unmatched\""), 25,
               "model = \"expression\"\nh = \"TL*sin(x1)\"\nparameters = { TL = 2.0 }");
  const std::string file = dir_.write("p.toml", text).string();
  struct Case {
    Args args;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{"--grid", "plant.parameters.TLL=1:2:2"},
       "sweep: --grid plant.parameters.TLL=1:2:2: plant.parameters.TLL: the scenario has no "
       "parameter \"TLL\" (did you mean \"TL\"?); its [plant.parameters]: TL\n"},
      {{"--samples", "2", "--vary", "plant.parameters.T=uniform(1,2)"},
       "sweep: --vary plant.parameters.T=uniform(1,2): plant.parameters.T: the scenario has no "
       "parameter \"T\" (did you mean \"TL\"?); its [plant.parameters]: TL\n"},
      {{"--samples", "2", "--vary", "controller.BRL.law.epsilno=normal(-1,2)"},
       "sweep: --vary controller.BRL.law.epsilno=normal(-1,2): --set "
       "controller.BRL.law.epsilno=-1: controller[0].law.epsilno: unknown key (did you mean "
       "\"epsilon\"?); allowed here: a, discretization, epsilon, kappa, layer, sampled_safe, "
       "type\n"},
      {{"--grid", "controller.BRL.c1=1:2:2", "--samples", "2", "--vary",
        "controller.BRL.c1=uniform(1,2)"},
       "sweep: --vary controller.BRL.c1=uniform(1,2): controller.BRL.c1 is swept already by --grid "
       "controller.BRL.c1=1:2:2\n"},
      {{"--grid", "paper.BRL.iae=1:2:2"},
       "sweep: --grid paper.BRL.iae=1:2:2: paper.BRL.iae: the [paper] values are the paper's, "
       "shown beside ours; no run reads them\n"},
  };
  for (const auto& c : cases) {
    Args words{"sweep", file, "-q", "-o", path("keys")};
    words.insert(words.end(), c.args.begin(), c.args.end());
    const CliResult r = run_cli(words);
    EXPECT_EQ(r.code, 2) << command_line(c.args);
    EXPECT_EQ(r.err, c.expected) << command_line(c.args);
  }
  EXPECT_FALSE(fs::exists(dir_ / "keys"));
  // The parameter that exists is swept.
  ASSERT_EQ(run_cli({"sweep", file, "-q", "--no-figures", "-o", path("tl"), "--grid",
                     "plant.parameters.TL=1:3:3"})
                .code,
            0);
  const auto rows = read_csv(dir_ / "tl" / "sweep.csv");
  ASSERT_EQ(rows.size(), 1u + 3u * 2u);
  EXPECT_EQ(rows[0][1], "plant.parameters.TL");
  // Different plants give different steady errors: the key reached the runs.
  EXPECT_NE(rows[1][6], rows[5][6]);
}

// A physical parameter drawn reaches the plant through every expression that uses it: with
// b = K / J, each draw of K is a different input gain, so every run's iau (the command's
// integral, which scales as 1 / b) differs; a parameter no expression uses is refused before
// any run.
TEST_F(Sweep, AParameterDrawnChangesTheInputGainOfEveryRun) {
  const std::string motor = dir_.write("motor.toml", adrcsm_test::kDcMotor).string();
  for (const Args& spec :
       {Args{"--samples", "6", "--vary", "plant.parameters.K=uniform(0.35,0.65)"},
        Args{"--grid", "plant.parameters.K=0.35:0.65:6"}}) {
    Args words{"sweep", motor, "-q", "--no-figures", "-o", path("k" + spec[0])};
    words.insert(words.end(), spec.begin(), spec.end());
    ASSERT_EQ(run_cli(words).code, 0) << command_line(spec);
    const auto rows = read_csv(dir_ / ("k" + spec[0]) / "sweep.csv");
    ASSERT_EQ(rows.size(), 7u);
    const std::size_t k = column(rows[0], "plant.parameters.K"), iau = column(rows[0], "iau");
    std::set<std::string> ks, iaus;
    for (std::size_t i = 1; i < rows.size(); ++i) ks.insert(rows[i][k]), iaus.insert(rows[i][iau]);
    EXPECT_EQ(ks.size(), 6u) << command_line(spec);
    EXPECT_EQ(iaus.size(), 6u) << command_line(spec);
  }
  // A parameter the file defines but no expression uses: the file itself is refused.
  std::string text = adrcsm_test::kDcMotor;
  text.replace(text.find("K = 0.5"), 7, "K = 0.5\nL = 2e-3");
  const std::string unused = dir_.write("unused.toml", text).string();
  const CliResult r = run_cli({"sweep", unused, "-q", "-o", path("u"), "--samples", "2", "--vary",
                               "plant.parameters.L=uniform(1e-3,3e-3)"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "sweep: " + unused +
                       ":15: plant.parameters.L: not used by any expression of the plant "
                       "(used: B, J, K)\n");
  EXPECT_FALSE(fs::exists(dir_ / "u"));
}

// A --vary draw outside its key's range (c1 must be > 0; normal(1, 5) draws c1 <= 0 about
// 42% of the time) fails that run alone: its rows say completed = false, reason =
// invalid-draw, no metrics; every other run runs. A grid value outside the range is the
// user's choice and refuses the sweep (BadSpecsGetOneClearErrorLine).
TEST_F(Sweep, DrawOutsideTheKeysRangeFailsThatRunOnly) {
  const CliResult r = sweep({"--samples", "20", "--vary", "controller.BRL.c1=normal(1,5)", "--seed",
                             "1", "-q", "--no-figures", "-o", path("d")});
  EXPECT_EQ(r.code, 1) << r.err;
  const auto rows = read_csv(dir_ / "d" / "sweep.csv");
  ASSERT_EQ(rows.size(), 1u + 20u);  // BRL's key is swept: BRL alone runs
  ASSERT_EQ(rows[0][4], "completed");
  ASSERT_EQ(rows[0][5], "reason");
  long invalid = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double c1 = std::stod(rows[i][1]);
    const bool bad = rows[i][5] == "invalid-draw";
    EXPECT_EQ(bad, c1 <= 0) << "row " << i << ": c1 = " << c1;
    if (bad) {
      EXPECT_EQ(rows[i][4], "false");
      EXPECT_EQ(rows[i][6], "nan");
      if (rows[i][2] == "BRL") ++invalid;
    }
  }
  EXPECT_GT(invalid, 0);
  EXPECT_LT(invalid, 20);
  EXPECT_NE(r.err.find("sweep: " + std::to_string(invalid) +
                       " of 20 runs drew a value outside its key's allowed range (completed = "
                       "false, reason = invalid-draw in sweep.csv); the first, run "),
            std::string::npos)
      << r.err;
}

// --seed is a 64-bit unsigned integer: a negative one or one past 2^64 - 1 is an error, not
// a wrapped or saturated seed.
TEST_F(Sweep, SeedOutsideTheUnsigned64BitRangeIsRejected) {
  const Args mc = {"--samples", "1", "--vary", "plant.b=uniform(0.8,1.2)", "-q", "--no-figures"};
  for (const std::string seed : {"-1", "18446744073709551616", "1e3"}) {
    const CliResult r = sweep(mc, {"--seed", seed, "-o", path("seed")});
    EXPECT_EQ(r.code, 2) << seed;
    EXPECT_EQ(r.err,
              "sweep: --seed " + seed + ": expected an integer in [0, 18446744073709551615]\n");
  }
  EXPECT_FALSE(fs::exists(dir_ / "seed"));
  // The largest is a seed like any other: it draws what seed 2^64 - 1 draws, not seed 0's.
  ASSERT_EQ(sweep(mc, {"--seed", "18446744073709551615", "-o", path("max")}).code, 0);
  ASSERT_EQ(sweep(mc, {"--seed", "0", "-o", path("zero")}).code, 0);
  EXPECT_NE(read_file(dir_ / "max" / "sweep.csv"), read_file(dir_ / "zero" / "sweep.csv"));
}

// Sensor noise in a sweep: each Monte Carlo run draws its own stream, simulation.seed mixed
// with the sweep's --seed and the run's index (sim::run_noise_seed), so run i is `adrcsm run`
// with that seed and run i's draw; a grid point keeps the scenario's seed. The same bytes for
// any number of jobs and ranks.
TEST_F(Sweep, SensorNoiseIsAStreamPerRunTheSameOnAnyJobsAndRanks) {
  std::string text = adrcsm_test::kDcMotor;
  text.replace(text.find("[reference]"), 11,
               "[sensor.y]\nnoise = 2e-4\n[sensor.y_dot]\nnoise = 1e-2\n\n[reference]");
  const std::string noisy = dir_.write("noisy.toml", text).string();
  const Args mc = {"--samples", "4", "--vary", "sensor.y_dot.noise=uniform(0,1e-2)",
                   "--seed",    "9", "-q",     "--no-figures"};
  auto run_sweep = [&](const std::string& out, const Args& more) {
    Args words{"sweep", noisy, "-o", path(out)};
    words.insert(words.end(), mc.begin(), mc.end());
    words.insert(words.end(), more.begin(), more.end());
    return run_cli(words);
  };
  ASSERT_EQ(run_sweep("n1", {"--jobs", "1"}).code, 0);
  ASSERT_EQ(run_sweep("n2", {"--jobs", "2"}).code, 0);
  EXPECT_EQ(read_file(dir_ / "n1" / "sweep.csv"), read_file(dir_ / "n2" / "sweep.csv"));
  const auto rows = read_csv(dir_ / "n1" / "sweep.csv");
  ASSERT_EQ(rows.size(), 5u);
  const std::size_t tv = column(rows[0], "tv_u"), key = column(rows[0], "sensor.y_dot.noise");
  for (const std::size_t i : {std::size_t{1}, std::size_t{3}}) {
    const std::uint64_t seed = adrcsm::sim::run_noise_seed(1, 9, i - 1);
    const CliResult one = run_cli({"run", noisy, "-q", "--no-figures", "-o", path("one"), "--set",
                                   "simulation.seed=" + std::to_string(seed), "--set",
                                   "sensor.y_dot.noise=" + rows[i][key]});
    ASSERT_EQ(one.code, 0) << one.err;
    const json m = read_json(dir_ / "one" / "metrics.json");
    EXPECT_EQ(m["controllers"][0]["metrics"]["tv_u"].get<double>(), std::stod(rows[i][tv]))
        << "run " << i - 1;
  }
  // A grid point's noise is the scenario's: the same as adrcsm run at that point.
  ASSERT_EQ(run_cli({"sweep", noisy, "-q", "--no-figures", "-o", path("g"), "--grid",
                     "controller.BRL.c1=10:12:2"})
                .code,
            0);
  const auto grid = read_csv(dir_ / "g" / "sweep.csv");
  ASSERT_EQ(run_cli({"run", noisy, "-q", "--no-figures", "-o", path("g12"), "--set",
                     "controller.BRL.c1=12"})
                .code,
            0);
  EXPECT_EQ(
      read_json(dir_ / "g12" / "metrics.json")["controllers"][0]["metrics"]["tv_u"].get<double>(),
      std::stod(grid[2][column(grid[0], "tv_u")]));
#ifdef ADRCSM_MPIRUN
  Args mpi = mpirun_two_ranks();
  for (const std::string& w : {std::string("sweep"), noisy, std::string("-o"), path("nm"),
                               std::string("--jobs"), std::string("1")})
    mpi.push_back(w);
  mpi.insert(mpi.end(), mc.begin(), mc.end());
  const CliResult m = adrcsm_test::run_command(mpi);
  ASSERT_EQ(m.code, 0) << command_line(mpi) << "\n" << m.err;
  EXPECT_EQ(read_file(dir_ / "n1" / "sweep.csv"), read_file(dir_ / "nm" / "sweep.csv"));
#endif
}

TEST_F(Sweep, MpiRanksGiveTheThreadedBytes) {
#ifndef ADRCSM_MPIRUN
  GTEST_SKIP() << "adrcsm was built without MPI (configure with -DADRCSM_WITH_MPI=ON and "
                  "install libopenmpi-dev to run this test)";
#else
  const Args grid = {"--grid",    "controller.BRL.law.epsilon=10:80:3",
                     "--samples", "3",
                     "--vary",    "plant.b=normal(1,0.05)",
                     "--seed",    "5",
                     "-q",        "--no-figures"};
  ASSERT_EQ(sweep(grid, {"-o", path("t"), "--jobs", "2"}).code, 0);
  Args mpi = mpirun_two_ranks();
  for (const std::string& w : sweep_args(grid, {"-o", path("m"), "--jobs", "1"})) mpi.push_back(w);
  const CliResult m = adrcsm_test::run_command(mpi);
  ASSERT_EQ(m.code, 0) << command_line(mpi) << "\n" << m.err;
  EXPECT_EQ(read_file(dir_ / "t" / "sweep.csv"), read_file(dir_ / "m" / "sweep.csv"));
  for (const char* f : {"stats.json", "summary.md", "stats-BRL.csv"}) {
    EXPECT_FALSE(read_file(dir_ / "t" / f).empty()) << f;
    EXPECT_EQ(read_file(dir_ / "t" / f), read_file(dir_ / "m" / f)) << f;
  }
#endif
}

// stats.json against the same statistics computed here from sweep.csv's rows: the runs that
// completed with a defined value, their mean, sample standard deviation, extremes and
// type-7 quantiles; the completed runs with a null value counted as undefined.
TEST_F(Sweep, StatsJsonAgreesWithAComputationFromSweepCsv) {
  ASSERT_EQ(sweep({"--samples", "120", "--vary", "plant.b=uniform(0.8,1.2)", "--seed", "2",
                   "--metric", "all", "-q", "--no-figures", "-o", path("st")})
                .code,
            0);
  const auto rows = read_csv(dir_ / "st" / "sweep.csv");
  const json stats = read_json(dir_ / "st" / "stats.json");
  ASSERT_EQ(stats["points"].size(), 1u);
  const json& controllers = stats["points"][0]["controllers"];
  ASSERT_EQ(controllers.size(), 2u);
  const auto& header = rows[0];
  const std::size_t ctl = column(header, "controller"), done = column(header, "completed");
  int checked = 0;
  for (const json& c : controllers) {
    const std::string name = c["name"];
    long runs = 0, not_completed = 0;
    for (std::size_t i = 1; i < rows.size(); ++i)
      if (rows[i][ctl] == name) ++runs, not_completed += rows[i][done] != "true";
    EXPECT_EQ(c["runs"], runs);
    EXPECT_EQ(c["not_completed"], not_completed);
    for (const auto& [metric, st] : c["metrics"].items()) {
      std::vector<double> v;
      long undefined = 0;
      for (std::size_t i = 1; i < rows.size(); ++i) {
        if (rows[i][ctl] != name || rows[i][done] != "true") continue;
        const double x = std::stod(rows[i][column(header, metric)]);
        if (std::isfinite(x)) {
          v.push_back(x);
        } else {
          ++undefined;
        }
      }
      EXPECT_EQ(st["n"], static_cast<long>(v.size())) << name << " " << metric;
      EXPECT_EQ(st["undefined"], undefined) << name << " " << metric;
      if (v.size() < 2) continue;
      double sum = 0, squares = 0;
      for (double x : v) sum += x;
      const double mean = sum / static_cast<double>(v.size());
      for (double x : v) squares += (x - mean) * (x - mean);
      const double sd = std::sqrt(squares / static_cast<double>(v.size() - 1));
      const double scale = std::max({std::abs(mean), sd, 1e-300});
      const std::map<std::string, double> expected = {
          {"mean", mean},
          {"sd", sd},
          {"min", *std::min_element(v.begin(), v.end())},
          {"max", *std::max_element(v.begin(), v.end())},
          {"p5", type7(v, 0.05)},
          {"p50", type7(v, 0.5)},
          {"p95", type7(v, 0.95)}};
      for (const auto& [stat, value] : expected)
        EXPECT_NEAR(number(st[stat]), value, 1e-12 * scale) << name << " " << metric << " " << stat;
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);  // most of the 12 metrics of both controllers have values
}

// u_max_abs of a command that saturates at its first sample is u_max itself: with u_max drawn
// from uniform(1, 2), the metric's statistics are those of the draws. Each quantile is within
// four standard errors of the distribution's, sqrt(q (1 - q) / N) (B - A) for the q-quantile
// of a uniform(A, B), the mean within four of 1 / sqrt(12 N).
TEST_F(Sweep, QuantilesOfAUniformDrawAreWithinTheirSamplingError) {
  const long n = 400;
  ASSERT_EQ(sweep({"--samples", std::to_string(n), "--vary", "controller.BRL.u_max=uniform(1,2)",
                   "--metric", "u_max_abs", "-q", "--no-figures", "-o", path("u")})
                .code,
            0);
  const auto rows = read_csv(dir_ / "u" / "sweep.csv");
  ASSERT_EQ(rows.size(), 1u + static_cast<std::size_t>(n));  // BRL's key: BRL alone runs
  const std::size_t drawn = column(rows[0], "controller.BRL.u_max"),
                    peak = column(rows[0], "u_max_abs");
  for (std::size_t i = 1; i < rows.size(); ++i)
    ASSERT_EQ(std::stod(rows[i][peak]), std::stod(rows[i][drawn])) << "run " << rows[i][0];
  const json st =
      read_json(dir_ / "u" / "stats.json")["points"][0]["controllers"][0]["metrics"]["u_max_abs"];
  ASSERT_EQ(st["n"], n);
  const double N = static_cast<double>(n);
  for (const auto& [q, name] : {std::pair{0.05, "p5"}, {0.5, "p50"}, {0.95, "p95"}})
    EXPECT_NEAR(number(st[name]), 1.0 + q, 4.0 * std::sqrt(q * (1 - q) / N)) << name;
  EXPECT_NEAR(number(st["mean"]), 1.5, 4.0 / std::sqrt(12.0 * N));
  EXPECT_NEAR(number(st["sd"]), 1.0 / std::sqrt(12.0), 0.1 / std::sqrt(12.0));
  // P(min > 1 + 10 / N) = (1 - 10 / N)^N < e^-10.
  EXPECT_GE(number(st["min"]), 1.0);
  EXPECT_LT(number(st["min"]), 1.0 + 10.0 / N);
  EXPECT_LT(number(st["max"]), 2.0);
  EXPECT_GT(number(st["max"]), 2.0 - 10.0 / N);
}

// The RESO's forward-Euler step multiplies its error by 1 - omega0 T: at T = 1 ms it is
// unstable from omega0 = 2000, and the run ends at the state bound. With omega0 drawn from
// uniform(1000, 4000) about two thirds of the runs diverge: they are counted as not
// completed (with their reason) and left out of the statistics.
TEST_F(Sweep, RunsThatDivergeAreCountedAndLeftOutOfTheStatistics) {
  const long n = 60;
  const CliResult r = sweep({"--samples", std::to_string(n), "--vary",
                             "controller.BRL.observer.omega0=uniform(1000,4000)", "--seed", "3",
                             "-q", "--no-figures", "-o", path("f")});
  EXPECT_EQ(r.code, 1) << r.err;
  const auto rows = read_csv(dir_ / "f" / "sweep.csv");
  ASSERT_EQ(rows.size(), 1u + static_cast<std::size_t>(n));
  const std::size_t omega = column(rows[0], "controller.BRL.observer.omega0"),
                    done = column(rows[0], "completed");
  long failed = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double w = std::stod(rows[i][omega]);
    const bool completed = rows[i][done] == "true";
    failed += !completed;
    if (w < 2000) EXPECT_TRUE(completed) << "omega0 = " << w;
    if (w > 2200) EXPECT_FALSE(completed) << "omega0 = " << w;
  }
  EXPECT_GT(failed, n / 3);
  EXPECT_LT(failed, n);
  EXPECT_NE(r.err.find("sweep: " + std::to_string(failed) + " of " + std::to_string(n) +
                       " runs stopped early (completed = false in sweep.csv"),
            std::string::npos)
      << r.err;
  const json stats = read_json(dir_ / "f" / "stats.json");
  for (const json& c : {stats["points"][0]["controllers"][0], stats["controllers"][0]}) {
    EXPECT_EQ(c["name"], "BRL");
    EXPECT_EQ(c["runs"], n);
    EXPECT_EQ(c["not_completed"], failed);
    EXPECT_DOUBLE_EQ(c["not_completed_rate"].get<double>(),
                     static_cast<double>(failed) / static_cast<double>(n));
    long stopped = 0;
    for (const auto& [reason, count] : c["reasons"].items())
      if (reason != "completed") stopped += count.get<long>();
    EXPECT_EQ(stopped, failed);
    EXPECT_EQ(c["reasons"]["completed"], n - failed);
  }
  EXPECT_EQ(stats["points"][0]["controllers"][0]["metrics"]["steady_error"]["n"], n - failed);
  const std::string summary = read_file(dir_ / "f" / "summary.md");
  EXPECT_NE(summary.find("| BRL | " + std::to_string(n) + " | " + std::to_string(failed) + " | "),
            std::string::npos)
      << summary;
}

// The progress line shows at once with ADRCSM_PROGRESS_DELAY=0: on a terminal (script(1)'s
// pseudo-terminal is stderr) it is there, in a file it is not.
TEST_F(Sweep, TheProgressLineIsDrawnOnATerminalAndNotIntoAFile) {
  const std::string args =
      " sweep " + scenario() + " --samples 20 --vary 'plant.b=uniform(0.8,1.2)' --no-figures -o ";
  const CliResult file = adrcsm_test::run_command(
      {"sh", "-c", "ADRCSM_PROGRESS_DELAY=0 " + std::string(ADRCSM_CLI) + args + path("f")});
  ASSERT_EQ(file.code, 0) << file.err;
  EXPECT_EQ(file.err.find('\r'), std::string::npos) << file.err;
  if (std::system("command -v script > /dev/null 2>&1") != 0) GTEST_SKIP() << "no script(1)";
  const CliResult tty = adrcsm_test::run_command(
      {"script", "-qc", "ADRCSM_PROGRESS_DELAY=0 " + std::string(ADRCSM_CLI) + args + path("t"),
       "/dev/null"});
  ASSERT_EQ(tty.code, 0) << tty.out << tty.err;
  EXPECT_NE(tty.out.find("\rsweep ["), std::string::npos) << tty.out;
}

TEST_F(Sweep, MetricPicksWhatIsShownAndAnUnknownOneIsAnError) {
  const Args mc = {"--samples", "3", "--vary", "plant.b=uniform(0.8,1.2)", "-q", "--no-figures"};
  for (const std::string given : {"steady_eror", "iau,steady_eror"}) {
    const CliResult r = sweep(mc, {"--metric", given, "-o", path("m")});
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err,
              "sweep: --metric steady_eror: unknown metric; the metrics are steady_error, "
              "settling_time, first_entry_time, iau, tv_u, chattering_index, u_max_abs, e_ave, "
              "e_max, ise, itae, reaching_time, reaching_level, or all\n");
  }
  EXPECT_FALSE(fs::exists(dir_ / "m"));
  ASSERT_EQ(sweep(mc, {"--metric", "tv_u", "--metric", "iau,tv_u", "-o", path("m")}).code, 0);
  const json stats = read_json(dir_ / "m" / "stats.json");
  std::set<std::string> units, shown;
  for (const auto& [m, unit] : stats["units"].items()) units.insert(m);
  for (const auto& [m, st] : stats["points"][0]["controllers"][0]["metrics"].items())
    shown.insert(m);
  EXPECT_EQ(units, (std::set<std::string>{"iau", "tv_u"}));
  EXPECT_EQ(shown, units);
  const std::string summary = read_file(dir_ / "m" / "summary.md");
  EXPECT_NE(summary.find("## iau ["), std::string::npos);
  EXPECT_NE(summary.find("## tv_u ["), std::string::npos);
  EXPECT_EQ(summary.find("## steady_error"), std::string::npos);
  // reaching_time's section says what it is measured against.
  ASSERT_EQ(sweep(mc, {"--metric", "reaching_time", "-o", path("r")}).code, 0);
  EXPECT_NE(read_file(dir_ / "r" / "summary.md")
                .find("## reaching_time [s]\n\nThe first time s is within reaching_level = "
                      "max(metrics.reaching_tolerance, 2 x the steady window's max \\|s\\|)"),
            std::string::npos);
}

// The controllers of sweep.csv, in row order, each once.
std::vector<std::string> controllers_in(const fs::path& csv) {
  const auto rows = read_csv(csv);
  std::vector<std::string> out;
  const std::size_t c = column(rows[0], "controller");
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (std::find(out.begin(), out.end(), rows[i][c]) == out.end()) out.push_back(rows[i][c]);
  return out;
}

TEST_F(Sweep, ASweepOfOneControllersKeysRunsThatControllerOnly) {
  using V = std::vector<std::string>;
  const Args brl = {"--grid", "controller.BRL.law.epsilon=10:30:3", "-q", "--no-figures"};
  ASSERT_EQ(sweep(brl, {"-o", path("one")}).code, 0);
  EXPECT_EQ(controllers_in(dir_ / "one" / "sweep.csv"), V{"BRL"});
  const json one = read_json(dir_ / "one" / "stats.json");
  ASSERT_EQ(one["controllers"].size(), 1u);
  EXPECT_EQ(one["controllers"][0]["name"], "BRL");
  EXPECT_FALSE(fs::exists(dir_ / "one" / "stats-CRL.csv"));
  // By index, as errors name it: controller[1] is CRL.
  ASSERT_EQ(
      sweep({"--grid", "controller[1].c1=5:10:2", "-q", "--no-figures", "-o", path("idx")}).code,
      0);
  EXPECT_EQ(controllers_in(dir_ / "idx" / "sweep.csv"), V{"CRL"});
  // --controllers names more: CRL runs too, the same run at every BRL epsilon.
  ASSERT_EQ(sweep(brl, {"--controllers", "CRL,BRL", "-o", path("both")}).code, 0);
  EXPECT_EQ(controllers_in(dir_ / "both" / "sweep.csv"), (V{"BRL", "CRL"}));
  const auto rows = read_csv(dir_ / "both" / "sweep.csv");
  ASSERT_EQ(rows.size(), 1u + 3u * 2u);
  const std::size_t steady = column(rows[0], "steady_error");
  EXPECT_EQ(rows[2][steady], rows[4][steady]);
  EXPECT_EQ(rows[2][steady], rows[6][steady]);
  EXPECT_NE(rows[1][steady], rows[3][steady]);  // BRL's do change
  // A key of no controller, or of two: every controller runs.
  ASSERT_EQ(
      sweep({"--grid", "simulation.duration=0.3:0.5:2", "-q", "--no-figures", "-o", path("plant")})
          .code,
      0);
  EXPECT_EQ(controllers_in(dir_ / "plant" / "sweep.csv"), (V{"BRL", "CRL"}));
  ASSERT_EQ(sweep(brl, {"--grid", "controller.CRL.c1=5:10:2", "-o", path("two")}).code, 0);
  EXPECT_EQ(controllers_in(dir_ / "two" / "sweep.csv"), (V{"BRL", "CRL"}));
  // Errors.
  const CliResult unknown = sweep(brl, {"--controllers", "BRL,PID", "-o", path("bad")});
  EXPECT_EQ(unknown.code, 2);
  EXPECT_EQ(unknown.err,
            "sweep: --controllers: no controller named \"PID\"; the scenario has: BRL, CRL\n");
  const CliResult left_out = sweep(brl, {"--controllers", "CRL", "-o", path("bad")});
  EXPECT_EQ(left_out.code, 2);
  EXPECT_EQ(left_out.err,
            "sweep: --grid controller.BRL.law.epsilon=10:30:3: sweeps a key of BRL, which "
            "--controllers leaves out\n");
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

// A grid with draws: one entry per grid point in stats.json, in grid order, each the
// statistics of that point's draws alone.
TEST_F(Sweep, AGridWithDrawsGivesStatisticsPerGridPoint) {
  const long draws = 15;
  ASSERT_EQ(
      sweep({"--grid", "controller.BRL.law.epsilon=10:50:3", "--samples", std::to_string(draws),
             "--vary", "plant.b=uniform(0.8,1.2)", "-q", "--no-figures", "-o", path("gd")})
          .code,
      0);
  const auto rows = read_csv(dir_ / "gd" / "sweep.csv");
  const json stats = read_json(dir_ / "gd" / "stats.json");
  ASSERT_EQ(stats["points"].size(), 3u);
  const std::size_t steady = column(rows[0], "steady_error"), ctl = column(rows[0], "controller");
  const double eps[] = {10, 30, 50};
  for (std::size_t p = 0; p < 3; ++p) {
    const json& point = stats["points"][p];
    EXPECT_DOUBLE_EQ(point["grid"]["controller.BRL.law.epsilon"].get<double>(), eps[p]);
    for (const json& c : point["controllers"]) {
      std::vector<double> v;
      for (std::size_t i = 1; i < rows.size(); ++i) {
        const long run = std::stol(rows[i][0]);
        if (run / draws == static_cast<long>(p) && rows[i][ctl] == c["name"])
          v.push_back(std::stod(rows[i][steady]));
      }
      ASSERT_EQ(v.size(), static_cast<std::size_t>(draws));
      const json& st = c["metrics"]["steady_error"];
      EXPECT_EQ(st["n"], draws);
      EXPECT_DOUBLE_EQ(number(st["p50"]), type7(v, 0.5)) << c["name"] << " point " << p;
      EXPECT_DOUBLE_EQ(number(st["p95"]), type7(v, 0.95)) << c["name"] << " point " << p;
    }
  }
  // stats-BRL.csv: a row per point.
  EXPECT_EQ(read_csv(dir_ / "gd" / "stats-BRL.csv").size(), 1u + 3u);
}

TEST_F(Sweep, StatisticsAreByteIdenticalForAnyNumberOfJobs) {
  const Args grid = {"--grid",    "controller.BRL.law.epsilon=10:80:3",
                     "--samples", "7",
                     "--vary",    "plant.b=normal(1,0.1)",
                     "--seed",    "9",
                     "--metric",  "all",
                     "-q",        "--no-figures"};
  expect_same_for_any_jobs(grid, "j", {"1", "2"},
                           {"stats.json", "summary.md", "stats-BRL.csv", "stats-CRL.csv"});
  // Draws alone: the CDF data too.
  const Args mc = {"--samples", "30", "--vary", "plant.b=uniform(0.8,1.2)", "-q", "--no-figures"};
  expect_same_for_any_jobs(mc, "m", {"1", "2"},
                           {"stats.json", "summary.md", "cdf-BRL.csv", "cdf-CRL.csv"});
}

// What gnuplot draws for each kind of sweep, read from the scripts: CDF steps for draws
// alone, the p50 with markers and its p5-p95 band along a 1-D grid, and heat maps whose
// colour scale is logarithmic exactly when the values span more than two decades.
TEST_F(Sweep, EachKindOfSweepHasItsFigures) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not on PATH";
  const Args mc = {"--samples", "20", "--vary", "plant.b=uniform(0.8,1.2)", "-q"};
  ASSERT_EQ(sweep(mc, {"--metric", "steady_error,iau", "-o", path("cdf")}).code, 0);
  for (const char* m : {"steady_error", "iau"}) {
    const std::string gp = read_file(dir_ / "cdf" / (std::string("cdf-") + m + ".gp"));
    EXPECT_NE(gp.find("with steps"), std::string::npos) << m;
    EXPECT_NE(gp.find(std::string(m) + " ["), std::string::npos) << m;  // its unit
    EXPECT_TRUE(fs::exists(dir_ / "cdf" / (std::string("cdf-") + m + ".png"))) << m;
  }
  EXPECT_NE(read_file(dir_ / "cdf" / "summary.md").find("![cdf-iau.png](cdf-iau.png)"),
            std::string::npos);

  const Args grid = {"--grid", "controller.BRL.law.epsilon=10:50:3", "--metric", "steady_error",
                     "-q"};
  ASSERT_EQ(
      sweep(grid, {"--samples", "5", "--vary", "plant.b=uniform(0.8,1.2)", "-o", path("band")})
          .code,
      0);
  const std::string band = read_file(dir_ / "band" / "sweep-steady_error.gp");
  EXPECT_NE(band.find("filledcurves"), std::string::npos);
  EXPECT_NE(band.find("linespoints"), std::string::npos);
  ASSERT_EQ(sweep(grid, {"-o", path("line")}).code, 0);
  const std::string line = read_file(dir_ / "line" / "sweep-steady_error.gp");
  EXPECT_EQ(line.find("filledcurves"), std::string::npos);
  EXPECT_NE(line.find("linespoints"), std::string::npos);

  const Args map = {"--grid",   "controller.BRL.law.epsilon=10:100:4",
                    "--grid",   "controller.BRL.observer.omega0=5:50:4",
                    "--metric", "steady_error,chattering_index",
                    "-q"};
  for (const bool log : {false, true}) {
    const std::string out = path(log ? "map-log" : "map");
    Args more = {"-o", out};
    if (log) more.push_back("--log");
    ASSERT_EQ(sweep(map, more).code, 0);
    const auto rows = read_csv(fs::path(out) / "stats-BRL.csv");
    for (const std::string m : {"steady_error", "chattering_index"}) {
      double lo = INFINITY, hi = 0;
      for (std::size_t i = 1; i < rows.size(); ++i) {
        const double v = std::stod(rows[i][column(rows[0], m + ".p50")]);
        lo = std::min(lo, v), hi = std::max(hi, v);
      }
      const std::string gp = read_file(fs::path(out) / ("sweep-BRL-" + m + ".gp"));
      EXPECT_EQ(gp.find("set logscale cb") != std::string::npos, log || hi > 100 * lo)
          << m << ": " << lo << " to " << hi;
      EXPECT_NE(gp.find("set cblabel '" + m + " ["), std::string::npos) << m;
    }
  }
}

// cdf-BRL.csv is what the CDF figure draws: the completed runs' values from sweep.csv in
// ascending order, each with the fraction of completed runs at or below it (i / n), after a
// first row (min, 0); the runs that diverged are in neither.
TEST_F(Sweep, TheCdfDataAreTheCompletedRunsSortedValues) {
  const long n = 40;
  sweep({"--samples", std::to_string(n), "--vary",
         "controller.BRL.observer.omega0=uniform(1000,4000)", "--seed", "4", "--metric",
         "steady_error", "-q", "--no-figures", "-o", path("c")});
  const auto rows = read_csv(dir_ / "c" / "sweep.csv");
  std::vector<double> expected;
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i][column(rows[0], "completed")] == "true")
      expected.push_back(std::stod(rows[i][column(rows[0], "steady_error")]));
  std::sort(expected.begin(), expected.end());
  ASSERT_GT(expected.size(), 5u);
  ASSERT_LT(expected.size(), static_cast<std::size_t>(n));
  const auto cdf = read_csv(dir_ / "c" / "cdf-BRL.csv");
  ASSERT_EQ(cdf.size(), 1u + 1u + expected.size());
  const std::size_t x = column(cdf[0], "steady_error"), f = column(cdf[0], "steady_error.F");
  EXPECT_EQ(std::stod(cdf[1][x]), expected[0]);
  EXPECT_EQ(std::stod(cdf[1][f]), 0.0);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(std::stod(cdf[2 + i][x]), expected[i]) << i;
    EXPECT_DOUBLE_EQ(std::stod(cdf[2 + i][f]),
                     static_cast<double>(i + 1) / static_cast<double>(expected.size()))
        << i;
  }
}

// A sweep whose sweep.csv cannot be written (files limited to 64 KiB, as a full disk) stops
// at the end of the first block of 1024 runs, not after all 3000, and publishes nothing:
// the error names the user's folder, and no staging folder is left. The runs are 10 samples
// long: their rows, not their length, fill the file.
TEST_F(Sweep, AWriteErrorStopsTheSweepAtTheNextBlockAndPublishesNothing) {
  const CliResult r = run_cli_with_file_limit(
      sweep_args({"--grid", "controller.BRL.c1=10:30:3000", "--set", "simulation.duration=0.01",
                  "--set", "metrics.steady_window=0.005", "-o", path("full"), "-q"}),
      64);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "sweep: error writing '" + path("full") +
                       "/sweep.csv': File too large; stopped after 1024 of 3000 runs, nothing "
                       "published (" +
                       path("full") + " is as it was)\n");
  std::set<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir_.path()))
    left.insert(e.path().filename().string());
  EXPECT_EQ(left, (std::set<std::string>{"s.toml"}));
}

// Keys of one MATLAB name ("a-b" and "a_b" controllers' c1) are numbered in sweep.mat; matio
// refused the second name before, and the whole sweep was lost after its runs.
TEST_F(Sweep, SweptKeysOfOneMatlabNameAreNumberedInSweepMat) {
  std::string text = adrcsm_test::kUnmatchedPair;
  text.replace(text.find("name = \"BRL\""), 12, "name = \"a-b\"");
  text.replace(text.find("name = \"CRL\""), 12, "name = \"a_b\"");
  dir_.write("s.toml", text);
  const CliResult r =
      sweep({"--grid", "controller.a-b.c1=10:30:2", "--grid", "controller.a_b.c1=10:30:2",
             "--format", "csv,mat", "-o", path("mat"), "-q", "--no-figures"});
  if (r.err.find("built without .mat output") != std::string::npos) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_GT(std::filesystem::file_size(dir_ / "mat" / "sweep.mat"), 0u);
  EXPECT_EQ(read_csv(dir_ / "mat" / "sweep.csv").size(), 4u * 2u + 1u);
}

}  // namespace
