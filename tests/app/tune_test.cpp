// adrcsm tune, run as a user runs it: a known optimum found, the paper plant tuned at least as
// well as a grid of the same cost, robust evaluations that agree with adrcsm sweep's draws,
// the same result for any --jobs, constraints kept or reported infeasible, and the error
// line each bad argument gets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/files.hpp"
#include "support/scenarios.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using adrcsm_test::CliResult;
using adrcsm_test::read_csv;
using adrcsm_test::read_file;
using adrcsm_test::run_cli;
using adrcsm_test::TempDir;
using Args = std::vector<std::string>;
using nlohmann::json;

json read_json(const fs::path& path) { return json::parse(read_file(path)); }

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return static_cast<std::size_t>(it - header.begin());
}

// x1'' = h with h a constant of the parameters and the input scaled away (b = 1e-300: b u
// is below h's last bit), so x1 = h t^2 / 2 exactly under RK4 and, with xd = 0, e_max =
// h t_last^2 / 2: least at p = 1, q = 2, r = 1, where h = 1 (t_last = 0.99 s).
const char* kQuadratic = R"(name = "quadratic"
[simulation]
duration = 1.0
sample_time = 0.01
[plant]
model = "expression"
b = 1e-300
h = "1 + (p - 1)^2 + (q - 2)^2 + log10(r)^2"
[plant.parameters]
p = 0.0
q = 0.0
r = 10.0
[reference]
signal = "expression"
xd = "0"
[[controller]]
name = "C"
c1 = 1.0
law = { type = "crl", epsilon = 1.0 }
)";

// The paper's nominal plant (eq. 57), BRL with the model observer, Table 1's gains, 1 kHz,
// a unit step for 2 s.
const std::string kPaperBrl =
    "name = \"paper-brl\"\n" + adrcsm_test::nominal_tables("2.0") +
    adrcsm_test::model_controller("BRL", "30.0", R"(type = "brl", epsilon = 100.0, a = 0.5)");

class Tune : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.write("q.toml", kQuadratic);
    dir_.write("paper.toml", kPaperBrl);
    dir_.write("s.toml", adrcsm_test::kUnmatchedPair);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  CliResult tune(const std::string& scenario, const Args& args) const {
    Args words{"tune", path(scenario)};
    words.insert(words.end(), args.begin(), args.end());
    return run_cli(words);
  }
  TempDir dir_;
};

TEST_F(Tune, FindsTheKnownOptimumOfAQuadraticToOneThousandth) {
  const CliResult r =
      tune("q.toml", {"--free", "plant.parameters.p=-3:5", "--free", "plant.parameters.q=-3:5",
                      "--free", "plant.parameters.r=0.01:100", "--objective", "e_max", "--budget",
                      "150", "-q", "--no-figures", "-o", path("o")});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = read_json(dir_ / "o" / "tune.json");
  EXPECT_NEAR(j["best"]["plant.parameters.p"].get<double>(), 1.0, 1e-3);
  EXPECT_NEAR(j["best"]["plant.parameters.q"].get<double>(), 2.0, 1e-3);
  // r spans four decades: searched on a log scale, found to a thousandth of a decade.
  EXPECT_EQ(j["free"][2]["scale"], "log");
  EXPECT_NEAR(std::log10(j["best"]["plant.parameters.r"].get<double>()), 0.0, 1e-3);
  EXPECT_NEAR(j["objective"]["value"].get<double>(), 0.99 * 0.99 / 2, 1e-6);
  EXPECT_LE(j["evaluations"].get<long>(), 150);
  // Evaluation 0 is the scenario as given: h = 1 + 1 + 4 + 1 = 7.
  EXPECT_EQ(j["history"][0]["stage"], "scenario");
  EXPECT_NEAR(j["scenario_values"]["objective"].get<double>(), 7 * 0.99 * 0.99 / 2, 1e-12);
  // tuned.toml holds the best values: its own run gives the best objective, to the bit.
  const json tuned = read_json(dir_ / "o" / "tuned" / "metrics.json");
  EXPECT_EQ(tuned["controllers"][0]["metrics"]["e_max"].get<double>(),
            j["objective"]["value"].get<double>());
  ASSERT_EQ(run_cli({"run", path("o/tuned.toml"), "-q", "--no-figures", "-o", path("again")}).code,
            0);
  EXPECT_EQ(read_json(dir_ / "again" / "metrics.json")["controllers"][0]["metrics"]["e_max"],
            tuned["controllers"][0]["metrics"]["e_max"]);
}

// tuned.toml's header echoes the scenario's file name: a name with a newline, a key after it
// and a byte that is no UTF-8 stays one comment line, and tuned.toml loads as written (a
// newline there started a key, or broke the file after the whole budget).
TEST_F(Tune, TheHeaderOfTunedTomlStaysACommentWhateverTheFileName) {
  // 0xff, an overlong "/" (C0 AF) and a surrogate (ED A0 80): none is UTF-8 toml++ reads.
  const std::string name = "q\nname = \"injected\"\n\xff\xc0\xaf\xed\xa0\x80.toml";
  dir_.write(name, kQuadratic);
  const CliResult r = tune(name, {"--free", "plant.parameters.p=-3:5", "--objective", "e_max",
                                  "--budget", "5", "-q", "--no-figures", "-o", path("o")});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string tuned = read_file(dir_ / "o" / "tuned.toml");
  EXPECT_EQ(tuned.rfind("# q\\nname = \"injected\"\\n\\xff\\xc0\\xaf\\xed\\xa0\\x80.toml tuned by "
                        "adrcsm tune",
                        0),
            0u)
      << tuned;
  const CliResult check = run_cli({"check", path("o/tuned.toml")});
  EXPECT_EQ(check.code, 0) << check.err;
  EXPECT_EQ(check.out, path("o/tuned.toml") + ": ok (1 controller)\n");
}

// A data reference's file is beside the scenario: tuned.toml, written elsewhere, names it by
// its absolute path and runs as written.
TEST_F(Tune, TunedTomlOfADataReferenceFindsItsFile) {
  std::filesystem::create_directories(dir_ / "in");
  dir_.write("in/move.csv", "t,xd\n0,0\n0.5,1\n");
  dir_.write("in/data.toml",
             "name = \"data\"\n" +
                 adrcsm_test::nominal_tables(
                     "0.5", "signal = \"data\"\nfile = \"move.csv\"\nbandwidth = 40\n") +
                 adrcsm_test::model_controller("BRL", "30.0",
                                               R"(type = "brl", epsilon = 100.0, a = 0.5)"));
  const CliResult r =
      tune("in/data.toml", {"--free", "controller.BRL.c1=5:40", "--objective", "itae", "--budget",
                            "4", "-q", "--no-figures", "-o", path("o")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(read_file(dir_ / "o" / "tuned.toml").find("file = '" + path("in/move.csv") + "'"),
            std::string::npos)
      << read_file(dir_ / "o" / "tuned.toml");
  EXPECT_EQ(run_cli({"check", path("o/tuned.toml")}).code, 0);
}

// The paper's bounds, read as a decade either side of Table 1's c1 = 30 and eps = 100.
TEST_F(Tune, OnThePaperPlantSixtyFourEvaluationsBeatAnEightByEightGrid) {
  const std::string objective = "ise + 1e-6*tv_u";
  ASSERT_EQ(run_cli({"sweep", path("paper.toml"), "--grid", "controller.BRL.c1=3:300:8", "--grid",
                     "controller.BRL.law.epsilon=10:1000:8", "--metric", "all", "-q",
                     "--no-figures", "-o", path("grid")})
                .code,
            0);
  const auto rows = read_csv(dir_ / "grid" / "sweep.csv");
  ASSERT_EQ(rows.size(), 65u);
  const std::size_t ise = column(rows[0], "ise"), tv_u = column(rows[0], "tv_u");
  double grid_best = INFINITY;
  for (std::size_t i = 1; i < rows.size(); ++i)
    grid_best = std::min(grid_best, std::stod(rows[i][ise]) + 1e-6 * std::stod(rows[i][tv_u]));
  ASSERT_TRUE(std::isfinite(grid_best));

  const CliResult r = tune("paper.toml", {"--free", "controller.BRL.c1=3:300", "--free",
                                          "controller.BRL.law.epsilon=10:1000", "--objective",
                                          objective, "--budget", "64", "-q", "-o", path("t")});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = read_json(dir_ / "t" / "tune.json");
  EXPECT_EQ(j["evaluations"].get<long>(), 64);
  EXPECT_LE(j["objective"]["value"].get<double>(), grid_best);
  // The tuned run's own metrics give the same objective.
  const json m = read_json(dir_ / "t" / "tuned" / "metrics.json")["controllers"][0]["metrics"];
  EXPECT_DOUBLE_EQ(m["ise"].get<double>() + 1e-6 * m["tv_u"].get<double>(),
                   j["objective"]["value"].get<double>());
  for (const char* f : {"convergence.png", "summary.md", "history.csv", "tuned.toml"})
    EXPECT_TRUE(fs::is_regular_file(dir_ / "t" / f)) << f;
}

// Draw j of every evaluation is run j of adrcsm sweep with the same --vary and --seed: the
// scenario's p95 of the objective is that of the sweep's rows, computed here.
TEST_F(Tune, ARobustEvaluationIsTheStatisticOfTheSweepsDraws) {
  const Args vary = {"--vary", "plant.b=uniform(0.7,1.3)", "--samples", "9", "--seed", "5"};
  Args sweep = {"sweep",        path("s.toml"), "--controllers", "BRL", "-q",
                "--no-figures", "-o",           path("mc")};
  sweep.insert(sweep.end(), vary.begin(), vary.end());
  ASSERT_EQ(run_cli(sweep).code, 0);
  const auto rows = read_csv(dir_ / "mc" / "sweep.csv");
  ASSERT_EQ(rows.size(), 10u);
  const std::size_t itae = column(rows[0], "itae"), u_max = column(rows[0], "u_max_abs");
  std::vector<double> f, g;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    f.push_back(std::stod(rows[i][itae]));
    g.push_back(std::stod(rows[i][u_max]) - 60.0);
  }
  // p95 by its definition: order statistics, h = 0.95 (n - 1) = 7.6.
  auto p95 = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[7] + 0.6 * (v[8] - v[7]);
  };
  Args args = {"--controller", "BRL",    "--free",       "controller.BRL.c1=5:20",
               "--objective",  "itae",   "--constraint", "u_max_abs <= 60",
               "--budget",     "8",      "-q",           "--no-figures",
               "-o",           path("t")};
  args.insert(args.end(), vary.begin(), vary.end());
  ASSERT_EQ(tune("s.toml", args).code, 0);
  const json j = read_json(dir_ / "t" / "tune.json");
  EXPECT_DOUBLE_EQ(j["scenario_values"]["objective"].get<double>(), p95(f));
  EXPECT_DOUBLE_EQ(j["scenario_values"]["g"][0].get<double>(), p95(g));
  EXPECT_EQ(j["statistic"], "p95");
  // And at the tuned point, found later in the search: the same draws there. (The value
  // as tune.json holds it, every digit.)
  Args at_best = {"sweep",
                  path("s.toml"),
                  "--controllers",
                  "BRL",
                  "-q",
                  "--no-figures",
                  "-o",
                  path("mc-best"),
                  "--set",
                  "controller.BRL.c1=" + j["best"]["controller.BRL.c1"].dump()};
  at_best.insert(at_best.end(), vary.begin(), vary.end());
  ASSERT_EQ(run_cli(at_best).code, 0);
  const auto best_rows = read_csv(dir_ / "mc-best" / "sweep.csv");
  std::vector<double> f_best;
  for (std::size_t i = 1; i < best_rows.size(); ++i)
    f_best.push_back(std::stod(best_rows[i][itae]));
  ASSERT_EQ(f_best.size(), 9u);
  EXPECT_DOUBLE_EQ(j["objective"]["value"].get<double>(), p95(f_best));
}

// A robust tune over a drawn physical parameter: with b = K / J, every draw of K is another
// plant (the sweep's iau differs in every draw), and the scenario's max over the draws is
// the sweep's.
TEST_F(Tune, ADrawnPhysicalParameterIsADifferentPlantInEveryDraw) {
  dir_.write("motor.toml", adrcsm_test::kDcMotor);
  const Args vary = {"--vary", "plant.parameters.K=uniform(0.35,0.65)", "--samples", "5", "--seed",
                     "3"};
  Args sweep = {"sweep", path("motor.toml"), "-q", "--no-figures", "-o", path("mc")};
  sweep.insert(sweep.end(), vary.begin(), vary.end());
  ASSERT_EQ(run_cli(sweep).code, 0);
  const auto rows = read_csv(dir_ / "mc" / "sweep.csv");
  ASSERT_EQ(rows.size(), 6u);
  const std::size_t iau = column(rows[0], "iau");
  std::set<double> values;
  for (std::size_t i = 1; i < rows.size(); ++i) values.insert(std::stod(rows[i][iau]));
  ASSERT_EQ(values.size(), 5u);
  Args args = {"--controller", "BRL",    "--free",      "controller.BRL.c1=5:20",
               "--objective",  "iau",    "--statistic", "max",
               "--budget",     "4",      "-q",          "--no-figures",
               "-o",           path("t")};
  args.insert(args.end(), vary.begin(), vary.end());
  ASSERT_EQ(tune("motor.toml", args).code, 0);
  const json j = read_json(dir_ / "t" / "tune.json");
  EXPECT_DOUBLE_EQ(j["scenario_values"]["objective"].get<double>(), *values.rbegin());
  // A parameter no expression uses, here one --free would add: refused before any run.
  const CliResult unused =
      tune("motor.toml", {"--controller", "BRL", "--free", "plant.parameters.L=1:2", "--objective",
                          "iau", "-q", "--no-figures", "-o", path("u")});
  EXPECT_EQ(unused.code, 2);
  EXPECT_NE(unused.err.find("plant.parameters.L: the scenario has no parameter \"L\""),
            std::string::npos)
      << unused.err;
  EXPECT_FALSE(fs::exists(dir_ / "u"));
}

TEST_F(Tune, TheSameSeedGivesTheSameResultForAnyNumberOfJobs) {
  const std::vector<Args> configurations = {
      {"--objective", "itae + 1e-3*iau", "--statistic", "mean"},
      {"--objective", "itae", "--constraint", "u_max_abs <= 60", "--statistic", "p95"}};
  for (std::size_t c = 0; c < configurations.size(); ++c) {
    const std::string tag = "c" + std::to_string(c) + "j";
    for (const char* jobs : {"1", "2"}) {
      Args args = {"--controller", "BRL",
                   "--free",       "controller.BRL.c1=2:40",
                   "--free",       "controller.BRL.observer.omega0=2:50",
                   "--vary",       "plant.b=normal(1,0.1)",
                   "--samples",    "4",
                   "--seed",       "9",
                   "--budget",     "20",
                   "--jobs",       jobs,
                   "-q",           "--no-figures",
                   "-o",           path(tag + jobs)};
      args.insert(args.end(), configurations[c].begin(), configurations[c].end());
      const CliResult r = tune("s.toml", args);
      ASSERT_EQ(r.code, 0) << r.err;
    }
    for (const char* f : {"tune.json", "history.csv", "tuned.toml"}) {
      const std::string one = read_file(dir_ / (tag + "1") / f);
      EXPECT_FALSE(one.empty()) << f;
      EXPECT_EQ(one, read_file(dir_ / (tag + "2") / f)) << tag << " " << f;
    }
  }
}

TEST_F(Tune, TheBestPointMeetsItsConstraintInAnIndependentRun) {
  const CliResult r =
      tune("paper.toml",
           {"--free", "controller.BRL.c1=3:300", "--free", "controller.BRL.law.epsilon=10:1000",
            "--objective", "itae", "--constraint", "u_max_abs <= 150", "--constraint",
            "chattering_index <= 2000", "--budget", "40", "-q", "--no-figures", "-o", path("c")});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = read_json(dir_ / "c" / "tune.json");
  EXPECT_TRUE(j["feasible"].get<bool>());
  // Table 1's gains saturate neither but violate both (u reaches 4712, see the paper plant's
  // figure 4): evaluation 0 is infeasible.
  EXPECT_FALSE(j["history"][0]["feasible"].get<bool>());
  // tuned.toml run on its own, not tune's tuned/ folder.
  ASSERT_EQ(run_cli({"run", path("c/tuned.toml"), "-q", "--no-figures", "-o", path("c-run")}).code,
            0);
  const json runs = read_json(dir_ / "c-run" / "metrics.json")["controllers"];
  ASSERT_EQ(runs.size(), 1u);
  const json m = runs[0]["metrics"];
  EXPECT_LE(m["u_max_abs"].get<double>(), 150.0);
  EXPECT_LE(m["chattering_index"].get<double>(), 2000.0);
  EXPECT_DOUBLE_EQ(j["constraints"][0]["g"].get<double>(), m["u_max_abs"].get<double>() - 150.0);
  EXPECT_DOUBLE_EQ(m["itae"].get<double>(), j["objective"]["value"].get<double>());
}

// From rest with the model observer, u(0) = eps B(c1) for the unit step, and B(s) = (pi/2) s
// for s >= 2a: |u| <= 200 is eps c1 <= 400/pi, and the least ITAE lies on that curve (the
// faster the sliding line, the better, as far as the limit lets it go).
TEST_F(Tune, AnInputLimitEndsOnTheCurveTheFirstSampleGives) {
  const CliResult r = tune(
      "paper.toml", {"--free", "controller.BRL.c1=3:300", "--free",
                     "controller.BRL.law.epsilon=10:1000", "--objective", "itae", "--constraint",
                     "u_max_abs <= 200", "--budget", "64", "-q", "--no-figures", "-o", path("u")});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = read_json(dir_ / "u" / "tune.json");
  const double c1 = j["best"]["controller.BRL.c1"], eps = j["best"]["controller.BRL.law.epsilon"];
  EXPECT_LE(eps * c1, 400 / std::numbers::pi * (1 + 1e-12));
  EXPECT_GE(eps * c1, 400 / std::numbers::pi * (1 - 1e-3));
  EXPECT_NEAR(j["metrics"]["tuned"]["u_max_abs"].get<double>(), std::numbers::pi / 2 * eps * c1,
              1e-9);
}

// DIRECT-L starts at the box's centre, here the scenario's own c1 = 30 (the log centre of
// [3, 300]) and a = 0.5, up to the last bits: it is not simulated twice.
TEST_F(Tune, APointEvaluatedAlreadyIsNotSimulatedAgain) {
  const CliResult r = tune("paper.toml", {"--free", "controller.BRL.c1=3:300", "--free",
                                          "controller.BRL.law.a=0.05:0.95", "--objective", "itae",
                                          "--budget", "12", "-q", "--no-figures", "-o", path("p")});
  ASSERT_EQ(r.code, 0) << r.err;
  const json h = read_json(dir_ / "p" / "tune.json")["history"];
  ASSERT_GE(h.size(), 2u);
  for (std::size_t i = 1; i < h.size(); ++i) {
    const double c1 = h[i]["values"][0], a = h[i]["values"][1];
    EXPECT_FALSE(std::abs(c1 - 30.0) < 1e-9 && std::abs(a - 0.5) < 1e-9) << "evaluation " << i;
  }
}

TEST_F(Tune, ConstraintsNoPointMeetsGiveAClearReportAndExitStatusOne) {
  const CliResult r = tune(
      "paper.toml", {"--free", "controller.BRL.c1=3:300", "--objective", "itae", "--constraint",
                     "u_max_abs <= 1e-6", "--budget", "12", "-q", "--no-figures", "-o", path("x")});
  EXPECT_EQ(r.code, 1);
  // COBYLA may stop short of the budget once its steps are below 1e-9 of the box.
  EXPECT_EQ(r.err.rfind("tune: no evaluation of ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(" met every constraint; the closest is evaluation "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("u_max_abs <= 1e-6: g = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(violated); no tuned.toml"), std::string::npos) << r.err;
  const json j = read_json(dir_ / "x" / "tune.json");
  EXPECT_FALSE(j["feasible"].get<bool>());
  EXPECT_TRUE(j["best"].is_null());
  EXPECT_TRUE(j["closest"].is_object());
  EXPECT_FALSE(fs::exists(dir_ / "x" / "tuned.toml"));
  EXPECT_NE(read_file(dir_ / "x" / "summary.md").find("**No evaluation met every constraint.**"),
            std::string::npos);
}

TEST_F(Tune, TheFreeKeysNameTheControllerWhereTheScenarioHasSeveral) {
  // s.toml has BRL and CRL: free keys of CRL alone tune CRL without --controller; keys of
  // both, or of none, need it.
  const CliResult r = tune("s.toml", {"--free", "controller.CRL.c1=1:10", "--objective", "itae",
                                      "--budget", "4", "-o", path("t"), "-q", "--no-figures"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(read_file(dir_ / "t" / "tune.json")).at("controller"), "CRL");
  const std::string need =
      "tune: --controller: the scenario has 2 controllers (BRL, CRL); name the one to tune, or "
      "free keys of one of them\n";
  EXPECT_EQ(tune("s.toml", {"--free", "controller.CRL.c1=1:10", "--free", "controller.BRL.c1=1:10",
                            "--objective", "itae"})
                .err,
            need);
  EXPECT_EQ(tune("s.toml", {"--free", "simulation.substeps=1:3", "--objective", "itae"}).err, need);
}

TEST_F(Tune, BadArgumentsGetOneClearErrorLine) {
  struct Case {
    Args args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--free", "controller.BRL.c2=1:10", "--objective", "itae"},
       "tune: --free controller.BRL.c2=1:10: --set controller.BRL.c2=1: controller[0].c2: "
       "unknown key (did you mean \"c1\"?); allowed here: b0, bandwidth, c1, law, name, observer, "
       "u_max"},
      {{"--free", "controller.BRL.c1=10:1", "--objective", "itae"},
       "tune: --free controller.BRL.c1=10:1: needs LO < HI"},
      {{"--free", "controller.BRL.c1=-1:10:log", "--objective", "itae"},
       "tune: --free controller.BRL.c1=-1:10:log: a log scale needs LO > 0"},
      {{"--free", "controller.BRL.c1=-1:10", "--objective", "itae"},
       "tune: --free controller.BRL.c1=-1:10: at controller.BRL.c1 = -1: "},
      {{"--free", "controller.BRL.c1=1:10", "--objective", "itaee"},
       "tune: --objective \"itaee\": unknown name \"itaee\" (did you mean \"itae\"?); the names "
       "are steady_error, settling_time,"},
      {{"--free", "controller.BRL.c1=1:10", "--objective", "itae <= 1"},
       "tune: --objective \"itae <= 1\": has the comparison <=; the objective is a number to "
       "minimise, a comparison belongs in --constraint"},
      {{"--free", "controller.BRL.c1=1:10", "--objective", "itae", "--constraint", "u_max_abs = 5"},
       "tune: --constraint \"u_max_abs = 5\": expected LHS <= RHS or LHS >= RHS, e.g. "
       "\"u_max_abs <= 50\""},
      {{"--free", "controller.BRL.c1=1:10"},
       "tune: give --objective, a formula in the metric names to minimise"},
      {{"--objective", "itae"}, "tune: nothing to tune; give --free KEY=LO:HI"},
      {{"--free", "controller.BRL.c1=1:10", "--objective", "itae", "--budget", "3"},
       "tune: --budget 3: 1 free key need at least 2 n + 2 = 4 evaluations"},
      {{"--free", "controller.BRL.c1=1:10", "--objective", "itae", "--statistic", "p95"},
       "tune: --statistic p95: needs --samples and --vary"},
      {{"--free", "controller.BRL.c1=1:10", "--objective", "itae", "--controller", "CRL"},
       "tune: --controller CRL: no controller named \"CRL\"; the scenario has: BRL"},
      {{"--free", "controller.BRL.c1=1:10", "--objective", "itae", "--seed", "-1"},
       "tune: --seed -1: expected an integer in [0, 18446744073709551615]"},
      {{"--free", "controller.BRL.c1=1:10", "--objective", "itae,tv_u"},
       "tune: --objective \"itae,tv_u\": has 2 comma-separated results; a formula is one value"},
      {{"--free", "controller.BRL.c1=1:10", "--objective", "itae=1"},
       "tune: --objective \"itae=1\": has =, which muParser reads as an assignment"},
      {{"--free", "controller.BRL.c1=1:10", "--objective", "1"},
       "tune: --objective \"1\": uses no metric, so every point is as good as any"},
      {{"--free", "controller.BRL.c1=1:10", "--free", "controller[0].c1=1:10", "--objective",
        "itae"},
       "tune: --free controller[0].c1=1:10: controller[0].c1 is free already by --free "
       "controller.BRL.c1=1:10"},
      {{"--free", "controller.BRL.c1=1:10", "--vary", "controller[0].c1=uniform(1,2)", "--samples",
        "3", "--objective", "itae"},
       "tune: --vary controller[0].c1=uniform(1,2): controller[0].c1 is free already by --free "
       "controller.BRL.c1=1:10"},
      {{"--free", "simulation.substeps=1:3", "--objective", "itae"},
       "tune: --free simulation.substeps=1:3: at simulation.substeps = 1.636619772367581"},
  };
  for (const auto& c : cases) {
    Args args = c.args;
    args.insert(args.end(), {"-q", "--no-figures", "-o", path("bad")});
    const CliResult r = tune("paper.toml", args);
    EXPECT_EQ(r.code, 2) << c.message;
    EXPECT_EQ(r.err.rfind(c.message, 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
  // Two controllers: a key of the other than --controller names is refused (without
  // --controller the keys name it: TheFreeKeysNameTheControllerWhereTheScenarioHasSeveral).
  const CliResult other = tune("s.toml", {"--controller", "BRL", "--free", "controller.CRL.c1=1:10",
                                          "--objective", "itae", "-q", "-o", path("bad")});
  EXPECT_EQ(other.err,
            "tune: --free controller.CRL.c1=1:10: a key of controller CRL; the tuned one "
            "is BRL\n");
  const CliResult idle = tune("s.toml", {"--controller", "BRL", "--free", "controller.BRL.c1=1:10",
                                         "--vary", "controller.CRL.c1=uniform(1,2)", "--samples",
                                         "3", "--objective", "itae", "-q", "-o", path("bad")});
  EXPECT_EQ(idle.err,
            "tune: --vary controller.CRL.c1=uniform(1,2): a key of controller CRL, which does not "
            "run (the tuned one is BRL)\n");
}

}  // namespace
