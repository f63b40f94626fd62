// The linear plants in scenario files: their keys' errors at the file's line, entries as
// expressions of [plant.parameters] (a --set or a draw of a parameter moves the matrices),
// the exact map refused where the input is not held, and the closed loop of a mass-spring
// written three ways (state space, transfer function, expression plant) giving one
// trajectory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <variant>
#include <vector>

#include "run/run.hpp"
#include "scenario/scenario.hpp"
#include "sim/state_space.hpp"
#include "support/temp_dir.hpp"

namespace {

using adrcsm_test::TempDir;

// m y'' + c y' + k y = u (m = 2, c = 3, k = 5) tracking sin(t) for 2 s at 1 ms under BRL
// (sampled-safe: no chattering to amplify last-bit differences) with a RESO; `plant` is the
// [plant] table's body.
std::string mass_spring_scenario(const std::string& plant) {
  return "name = \"ms\"\n[simulation]\nduration = 2.0\nsample_time = 0.001\n[plant]\n" + plant +
         "[plant.parameters]\nm = 2.0\nc = 3.0\nk = 5.0\n"
         "[reference]\nsignal = \"sine\"\n[[controller]]\nname = \"BRL\"\nc1 = 10.0\n"
         "law = { type = \"brl\", epsilon = 30.0, a = 0.5, sampled_safe = true }\n"
         "observer = { type = \"reso\", omega0 = 20.0 }\n";
}

const std::string kStateSpace =
    "model = \"state-space\"\nA = [[0, 1], [\"-k/m\", \"-c/m\"]]\nB = [0, \"1/m\"]\nC = [1, 0]\n";

std::string load_error(const TempDir& dir, const std::string& text) {
  try {
    adrcsm::scenario::load(dir.write("p.toml", text));
  } catch (const adrcsm::scenario::ScenarioError& e) {
    return e.what();
  }
  return "";
}

// Every trace row of the scenario's one controller.
std::vector<adrcsm::sim::TraceRow> rows_of(const adrcsm::scenario::Scenario& sc) {
  std::vector<adrcsm::sim::TraceRow> out;
  adrcsm::run::simulate_scenario(
      sc, nullptr, 1, true,
      [&](std::size_t, int, const adrcsm::sim::TraceRow& row) { out.push_back(row); });
  return out;
}

TEST(LinearPlantScenario, EntriesAreExpressionsOfTheParametersAndASetMovesThem) {
  TempDir dir;
  const auto file = dir.write("p.toml", mass_spring_scenario(kStateSpace));
  const auto sc = adrcsm::scenario::load(file);
  const auto& p = std::get<adrcsm::sim::StateSpaceParams>(sc.plant);
  EXPECT_EQ(p.A, (std::vector<std::vector<double>>{{0, 1}, {-2.5, -1.5}}));
  EXPECT_EQ(p.B, (std::vector<double>{0, 0.5}));
  const auto moved = adrcsm::scenario::load(file, {"plant.parameters.m=4"});
  const auto& q = std::get<adrcsm::sim::StateSpaceParams>(moved.plant);
  EXPECT_EQ(q.A, (std::vector<std::vector<double>>{{0, 1}, {-1.25, -0.75}}));
  EXPECT_EQ(q.B, (std::vector<double>{0, 0.25}));
}

TEST(LinearPlantScenario, EachBadTableIsAnErrorAtItsLineNamingTheSizes) {
  TempDir dir;
  const std::string file = (dir / "p.toml").string();
  struct Case {
    std::string plant, error;
  };
  const Case cases[] = {
      {"model = \"state-space\"\nA = [[0, 1], [0]]\nB = [0, 1]\nC = [1, 0]\n",
       file + ":7: plant.A: not square: row 2 has 1 entry and A has 2 rows"},
      {"model = \"state-space\"\nA = [[0, 1], [0, 0]]\nB = [0, 1, 0]\nC = [1, 0]\n",
       file + ":8: plant.B: 3 entries; A is 2 x 2, so B needs 2"},
      {"model = \"state-space\"\nA = [[0, 1], [0, \"-q\"]]\nB = [0, 1]\nC = [1, 0]\n",
       file + ":7: plant.A: "},
      {"model = \"state-space\"\nA = [[0, 1], [0, 0]]\nB = [1, 0]\nC = [1, 0]\n",
       file + ":9: plant.C: relative degree 1 (C B = 1 is not 0)"},
      {"model = \"state-space\"\nA = []\nB = [0, 1]\nC = [1, 0]\n",
       file + ":7: plant.A: expected an array of 1 to 6 rows, each an array of 1 to 6 numbers"},
      {"model = \"transfer-function\"\nnum = [1, 0, 0]\nden = [1, 3, 2]\n",
       file + ":7: plant.num: degree 2 is not below den's degree 2"},
      {"model = \"transfer-function\"\nnum = [1]\nden = [1, 0, 0, 0]\n",
       file + ":7: plant.num: relative degree 3 (den's degree 3 - num's 0)"},
  };
  for (const Case& c : cases) {
    const std::string error = load_error(dir, mass_spring_scenario(c.plant));
    EXPECT_EQ(error.rfind(c.error, 0), 0u) << "got: " << error << "\nwanted: " << c.error;
  }
}

TEST(LinearPlantScenario, TheExactMapIsRefusedWhereTheInputIsNotHeld) {
  TempDir dir;
  const std::string exact = kStateSpace + "integration = \"exact\"\n";
  EXPECT_EQ(load_error(dir, mass_spring_scenario(exact)), "");
  const std::string lag =
      load_error(dir, mass_spring_scenario(exact) + "[actuator]\ntime_constant = 0.01\n");
  EXPECT_NE(lag.find("plant.integration: \"exact\" is the map of an input held over each step, "
                     "and an actuator lag or an input disturbance varies the input within it: "
                     "use \"rk4\""),
            std::string::npos)
      << lag;
}

// One closed loop, three spellings of its plant: the state space and the expression plant
// run the same RK4 on the same equations (to the last bits of their different arithmetic),
// the transfer function its canonical realisation, and the exact map the same trajectory to
// RK4's error.
TEST(LinearPlantScenario, AMassSpringIsOneLoopAsStateSpaceTransferFunctionAndExpression) {
  TempDir dir;
  auto load = [&](const std::string& plant) {
    return rows_of(adrcsm::scenario::load(dir.write("p.toml", mass_spring_scenario(plant))));
  };
  const auto expression =
      load("model = \"expression\"\nb = \"1/m\"\nh = \"-(k/m)*x1 - (c/m)*x2\"\n");
  const auto ss = load(kStateSpace);
  const auto tf = load("model = \"transfer-function\"\nnum = [1]\nden = [\"m\", \"c\", \"k\"]\n");
  const auto exact = load(kStateSpace + "integration = \"exact\"\n");
  ASSERT_EQ(expression.size(), 2000u);  // t = 0, 1 ms, ..., 1.999 s
  for (const auto* other : {&ss, &tf, &exact}) ASSERT_EQ(other->size(), expression.size());
  double worst_ss = 0, worst_tf = 0, worst_exact = 0;
  for (std::size_t k = 0; k < expression.size(); ++k) {
    worst_ss = std::max(worst_ss, std::abs(ss[k].x1 - expression[k].x1));
    worst_tf = std::max(worst_tf, std::abs(tf[k].x1 - expression[k].x1));
    worst_exact = std::max(worst_exact, std::abs(exact[k].x1 - expression[k].x1));
  }
  std::printf("max |x1 - x1_expression|: state space %.3g, transfer function %.3g, exact %.3g\n",
              worst_ss, worst_tf, worst_exact);
  EXPECT_LT(worst_ss, 1e-12);
  EXPECT_LT(worst_tf, 1e-12);
  EXPECT_LT(worst_exact, 1e-9);
  // And it tracks: |e1| over the last second below 1e-3.
  double tail = 0;
  for (std::size_t k = 1000; k < ss.size(); ++k) tail = std::max(tail, std::abs(ss[k].e1));
  EXPECT_LT(tail, 1e-3);
}

}  // namespace
