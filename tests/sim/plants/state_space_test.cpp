// The linear plants (src/sim/state_space.hpp): the exact map against closed forms, RK4
// against the exact map, what a sample reports in the controller's frame, a transfer
// function against its state space, the RK4 step limit against the stability region's known
// edges, and the exact message of every problem.
#include "sim/state_space.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "support/files.hpp"
#include "support/temp_dir.hpp"

namespace adrcsm::sim {
namespace {

using Rows = std::vector<std::vector<double>>;

StateSpaceParams linear(Rows a, std::vector<double> b, std::vector<double> c,
                        LinearIntegration how = LinearIntegration::kExact) {
  StateSpaceParams p;
  p.A = std::move(a);
  p.B = std::move(b);
  p.C = std::move(c);
  p.integration = how;
  return p;
}

// m y'' + c y' + k y = u with m = 2, c = 3, k = 5.
StateSpaceParams mass_spring(LinearIntegration how = LinearIntegration::kExact) {
  return linear({{0, 1}, {-2.5, -1.5}}, {0, 0.5}, {1, 0}, how);
}

// Two masses (1 and 0.5) on a spring (k = 40) and a damper (c = 0.4), the force on the first,
// its position the output: order 4, relative degree 2, modes near 0 and 11 rad/s.
StateSpaceParams two_masses(LinearIntegration how) {
  const double k = 40, c = 0.4, m1 = 1, m2 = 0.5;
  return linear({{0, 1, 0, 0},
                 {-k / m1, -c / m1, k / m1, c / m1},
                 {0, 0, 0, 1},
                 {k / m2, c / m2, -k / m2, -c / m2}},
                {0, 1 / m1, 0, 0}, {1, 0, 0, 0}, how);
}

// v with 17 significant digits: read back as the same double.
std::string fmt_exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The states after `steps` steps of h from x0 with u = sin(3 t) held over each step.
std::vector<std::vector<double>> run(const Plant& plant, double h, int steps) {
  std::vector<double> x = plant.initial_state();
  x[0] = 0.1;
  std::vector<std::vector<double>> out{x};
  for (int k = 0; k < steps; ++k) {
    const double u[1] = {std::sin(3.0 * k * h)};
    plant.step(k * h, h, x, u);
    out.push_back(x);
  }
  return out;
}

TEST(StateSpaceExactMap, OfTheDoubleIntegratorIsItsPolynomial) {
  const StateSpacePlant plant(linear({{0, 1}, {0, 0}}, {0, 1}, {1, 0}));
  for (const double h : {1e-4, 1e-3, 0.5}) {
    const auto m = plant.exact_map(h);
    const double phi[2][2] = {{1, h}, {0, 1}}, gamma[2] = {h * h / 2, h};
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j)
        EXPECT_NEAR(m.phi[static_cast<std::size_t>(i) * kMaxLinearOrder + j], phi[i][j], 1e-15);
      EXPECT_NEAR(m.gamma[static_cast<std::size_t>(i)], gamma[i], 1e-15 * std::max(1.0, h));
    }
  }
}

TEST(StateSpaceExactMap, OfATriangularPairIsItsClosedForm) {
  // x1' = -x1 + x2, x2' = -3 x2 + u: exp(A h) = [[e1, (e1 - e3) / 2], [0, e3]] with
  // e1 = exp(-h), e3 = exp(-3 h), and its integral times B.
  const StateSpacePlant plant(linear({{-1, 1}, {0, -3}}, {0, 1}, {1, 0}));
  for (const double h : {1e-3, 0.1, 2.0}) {
    const auto m = plant.exact_map(h);
    const double e1 = std::exp(-h), e3 = std::exp(-3 * h);
    EXPECT_NEAR(m.phi[0], e1, 1e-15);
    EXPECT_NEAR(m.phi[1], (e1 - e3) / 2, 1e-15);
    EXPECT_NEAR(m.phi[kMaxLinearOrder], 0.0, 1e-15);
    EXPECT_NEAR(m.phi[kMaxLinearOrder + 1], e3, 1e-15);
    EXPECT_NEAR(m.gamma[0], ((1 - e1) - (1 - e3) / 3) / 2, 1e-15);
    EXPECT_NEAR(m.gamma[1], (1 - e3) / 3, 1e-15);
  }
}

// RK4's global error at h = 1 ms on modes up to 11 rad/s is of order t (w h)^4 w / 120, below
// 1e-9 here: the two integrations are independent computations of one trajectory.
TEST(StateSpacePlant, Rk4AndTheExactMapAgreeOnAFourthOrderPlant) {
  const StateSpacePlant exact(two_masses(LinearIntegration::kExact));
  const StateSpacePlant rk4(two_masses(LinearIntegration::kRk4));
  EXPECT_FALSE(rk4.exact_for_held_input());
  EXPECT_TRUE(exact.exact_for_held_input());
  const auto a = run(exact, 1e-3, 2000), b = run(rk4, 1e-3, 2000);
  double worst = 0, scale = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    for (std::size_t i = 0; i < 4; ++i) {
      worst = std::max(worst, std::abs(a[k][i] - b[k][i]));
      scale = std::max(scale, std::abs(a[k][i]));
    }
  EXPECT_GT(scale, 0.05);
  EXPECT_LT(worst, 1e-9 * scale);
}

TEST(StateSpacePlant, ASampleIsTheOutputItsRateAndTheLumpedDisturbance) {
  StateSpacePlant plant(mass_spring());
  EXPECT_EQ(plant.state_size(), 2u);
  EXPECT_EQ(plant.nominal_b(0), 0.5);  // C A B = 1 / m
  const std::vector<double> x{0.3, -1.2};
  const double u[1] = {7.0};
  const ChannelSample s = plant.sample(0, 0.0, x, u);
  EXPECT_EQ(s.y, 0.3);
  EXPECT_EQ(s.x1, 0.3);
  EXPECT_EQ(s.y_dot, -1.2);
  EXPECT_EQ(s.x2, -1.2);
  // y'' = -(k y + c y') / m + u / m, so e3 = -(y'' - b u) = (k y + c y') / m.
  EXPECT_DOUBLE_EQ(s.e3, (5 * 0.3 + 3 * -1.2) / 2);
  double dx[2];
  plant.derivative(0.0, x, u, dx);
  EXPECT_DOUBLE_EQ(dx[0], -1.2);
  EXPECT_DOUBLE_EQ(dx[1], -2.5 * 0.3 - 1.5 * -1.2 + 0.5 * 7.0);
}

TEST(TransferFunction, OneOverAMassSpringIsItsStateSpace) {
  TransferFunctionParams tf;
  tf.num = {0, 0, 1};  // leading zeros are dropped
  tf.den = {2, 3, 5};
  tf.integration = LinearIntegration::kExact;
  StateSpaceParams ss;
  ASSERT_EQ(realise(tf, ss).first, "");
  ASSERT_EQ(TransferFunctionModel::problem(tf).first, "");
  // Controllable canonical form: x2' = -(5 x1 + 3 x2) / 2 + u, y = x1 / 2.
  EXPECT_EQ(ss.A, (Rows{{0, 1}, {-2.5, -1.5}}));
  EXPECT_EQ(ss.B, (std::vector<double>{0, 1}));
  EXPECT_EQ(ss.C, (std::vector<double>{0.5, 0}));
  const auto plant = TransferFunctionModel::make(tf);
  StateSpacePlant direct(mass_spring());
  EXPECT_DOUBLE_EQ(plant->nominal_b(0), direct.nominal_b(0));
  // From rest, the same input: the same y (the canonical state is 2 x the position).
  std::vector<double> xa(2, 0.0), xb(2, 0.0);
  for (int k = 0; k < 1000; ++k) {
    const double u[1] = {std::cos(0.01 * k)};
    plant->step(k * 1e-3, 1e-3, xa, u);
    direct.step(k * 1e-3, 1e-3, xb, u);
    const double ya = plant->sample(0, 0, xa, u).y, yb = direct.sample(0, 0, xb, u).y;
    ASSERT_NEAR(ya, yb, 1e-13 * std::max(1e-3, std::abs(yb))) << k;
  }
}

TEST(StateSpacePlant, TheRk4StepLimitIsTheStabilityRegionsEdgeWithAMargin) {
  // On the negative real axis RK4 is stable for h lambda in [-2.785293563405, 0]; on the
  // imaginary axis up to 2 sqrt(2). 0.9 of each is the margin the plant keeps.
  const StateSpacePlant real(linear({{-100, 0}, {0, -1}}, {0, 1}, {1, 1}, LinearIntegration::kRk4));
  EXPECT_NEAR(real.max_stable_step(), 0.9 * 2.785293563405282 / 100, 1e-12);
  const StateSpacePlant oscillator(
      linear({{0, 1}, {-400, 0}}, {0, 1}, {1, 0}, LinearIntegration::kRk4));
  EXPECT_NEAR(oscillator.max_stable_step(), 0.9 * 2 * std::sqrt(2.0) / 20, 1e-12);
  const StateSpacePlant unstable(linear({{0, 1}, {0, 0}}, {0, 1}, {1, 0}, LinearIntegration::kRk4));
  EXPECT_EQ(unstable.max_stable_step(), INFINITY);  // eigenvalues 0: no limit
  EXPECT_EQ(StateSpacePlant(two_masses(LinearIntegration::kExact)).max_stable_step(), INFINITY);
}

// Octave's control package (c2d with a zero-order hold, then lsim) on the fourth-order
// plant from x0 = (0.1, 0, 0, 0) under the held input sin(3 t): y within 1e-9 of its largest
// value at every sample, for the exact map; RK4 within its own error (test above) of both.
TEST(StateSpacePlant, TheExactMapIsOctaveControlsZeroOrderHoldSimulation) {
  const std::string octave = ADRCSM_OCTAVE;
  if (octave.empty() || !std::filesystem::exists(octave))
    GTEST_SKIP() << "octave-cli not found (Debian's octave and octave-control): not compared";
  adrcsm_test::TempDir dir;
  const StateSpaceParams p = two_masses(LinearIntegration::kExact);
  const StateSpacePlant exact(p);
  const double h = 1e-3;
  const int steps = 2000;
  const auto xs = run(exact, h, steps);
  std::ofstream a(dir / "A.txt"), b(dir / "B.txt"), y(dir / "y.txt");
  for (const auto& row : p.A) {
    for (const double v : row) a << fmt_exact(v) << ' ';
    a << '\n';
  }
  for (const double v : p.B) b << fmt_exact(v) << '\n';
  for (const auto& x : xs) y << fmt_exact(x[0]) << '\n';  // C = e1
  a.close(), b.close(), y.close();
  const std::string script =
      "pkg load control; cd('" + dir.path().string() +
      "'); A = load('A.txt'); B = load('B.txt'); y = load('y.txt'); T = 1e-3; N = numel(y); "
      "t = (0:N-1)' * T; u = sin(3 * t); "
      "yo = lsim(c2d(ss(A, B, [1 0 0 0], 0), T, 'zoh'), u, t, [0.1; 0; 0; 0]); "
      "f = fopen('diff.txt', 'w'); fprintf(f, '%.17g %.17g', max(abs(yo(:) - y(:))), "
      "max(abs(y(:)))); fclose(f);";
  const std::string command = octave + " --no-gui --quiet --no-window-system --eval \"" + script +
                              "\" > " + (dir / "octave.log").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << adrcsm_test::read_file(dir / "octave.log");
  double worst = NAN, scale = NAN;
  std::ifstream in(dir / "diff.txt");
  ASSERT_TRUE(in >> worst >> scale) << adrcsm_test::read_file(dir / "octave.log");
  EXPECT_GT(scale, 0.05);
  EXPECT_LE(worst, 1e-9 * scale) << "max |y_octave - y| = " << worst;
  std::printf(
      "Octave's c2d + lsim against the exact map over %d samples: max |dy| = %.3g (of %.3g)\n",
      steps, worst, scale);
}

TEST(StateSpaceProblem, EachIsNamedWithItsSizesOrDegree) {
  using P = std::pair<std::string, std::string>;
  EXPECT_EQ(state_space_problem(mass_spring()), P{});
  EXPECT_EQ(state_space_problem(two_masses(LinearIntegration::kRk4)), P{});
  EXPECT_EQ(state_space_problem(linear({{0, 1}, {0}}, {0, 1}, {1, 0})),
            (P{"A", "not square: row 2 has 1 entry and A has 2 rows"}));
  EXPECT_EQ(state_space_problem(linear({{0, 1}, {0, 0}}, {0, 1, 0}, {1, 0})),
            (P{"B", "3 entries; A is 2 x 2, so B needs 2"}));
  auto x0 = mass_spring();
  x0.x0 = {1};
  EXPECT_EQ(state_space_problem(x0), (P{"x0", "1 entry; A is 2 x 2, so x0 needs 2"}));
  auto d = mass_spring();
  d.D = 0.5;
  EXPECT_EQ(state_space_problem(d).first, "D");
  EXPECT_EQ(state_space_problem(d).second,
            "0.5 is not 0: y = C x + D u then has relative degree 0; the controller acts on "
            "y'' and needs relative degree 2");
  EXPECT_EQ(state_space_problem(linear({{0, 1}, {0, 0}}, {1, 0}, {1, 0})),
            (P{"C",
               "relative degree 1 (C B = 1 is not 0): the controller acts on y'' and needs "
               "relative degree 2 (C B = 0, C A B != 0)"}));
  EXPECT_EQ(state_space_problem(linear({{0, 1, 0}, {0, 0, 1}, {0, 0, 0}}, {0, 0, 1}, {1, 0, 0})),
            (P{"C",
               "relative degree 3 (C B = C A B = 0): the controller acts on y'' and needs "
               "relative degree 2 (C B = 0, C A B != 0)"}));
  EXPECT_EQ(state_space_problem(linear({{-1, 0}, {0, -2}}, {0, 1}, {1, 0})),
            (P{"C", "C B = C A B = 0: the input does not reach the output (no relative degree)"}));
}

TEST(TransferFunctionProblem, EachIsNamedWithItsDegrees) {
  using P = std::pair<std::string, std::string>;
  auto tf = [](std::vector<double> num, std::vector<double> den) {
    TransferFunctionParams p;
    p.num = std::move(num);
    p.den = std::move(den);
    return TransferFunctionModel::problem(p);
  };
  EXPECT_EQ(tf({1}, {1, 0, 0}), P{});
  EXPECT_EQ(tf({1, 2}, {1, 3, 0, 4}), P{});
  EXPECT_EQ(tf({1}, {3}),
            (P{"den", "degree 0 (one coefficient): a transfer function of order 0 has no state"}));
  EXPECT_EQ(tf({1}, {0, 1, 1}),
            (P{"den",
               "the leading coefficient is 0: den's length sets its degree, so write it without "
               "leading zeros"}));
  EXPECT_EQ(tf({0, 0}, {1, 1, 1}), (P{"num", "every coefficient is 0: y does not depend on u"}));
  EXPECT_EQ(tf({1, 0, 0}, {1, 1, 1}),
            (P{"num",
               "degree 2 is not below den's degree 2: the transfer function is not "
               "strictly proper"}));
  EXPECT_EQ(tf({1, 1}, {1, 1, 1}),
            (P{"num",
               "relative degree 1 (den's degree 2 - num's 1): the controller acts on y'' and "
               "needs relative degree 2"}));
  EXPECT_EQ(tf({1}, {1, 1, 1, 1}),
            (P{"num",
               "relative degree 3 (den's degree 3 - num's 0): the controller acts on y'' and "
               "needs relative degree 2"}));
}

}  // namespace
}  // namespace adrcsm::sim
