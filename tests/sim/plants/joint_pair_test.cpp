// The simulated joint pair (a stand-in for the paper's robot, not a model of it): its
// mechanics (energy, positive inertia, coupling), friction, torque limits, sensors, the
// lumped disturbance it reports and its parameter checks.
#include "sim/joint_pair.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace adrcsm::sim {
namespace {

using State = std::array<double, 4>;
using Torque = std::array<double, 2>;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

// Classic RK4 over one step with u held, written here independently of any simulator.
State rk4_step(const Plant& plant, const State& x, const Torque& u, double h) {
  auto f = [&](const State& s) {
    State d{};
    plant.derivative(0.0, s, u, d);
    return d;
  };
  auto add = [](const State& a, const State& b, double k) {
    State r{};
    for (std::size_t i = 0; i < 4; ++i) r[i] = a[i] + k * b[i];
    return r;
  };
  const State k1 = f(x);
  const State k2 = f(add(x, k1, 0.5 * h));
  const State k3 = f(add(x, k2, 0.5 * h));
  const State k4 = f(add(x, k3, h));
  State out{};
  for (std::size_t i = 0; i < 4; ++i)
    out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return out;
}

double kinetic_energy(const JointPair& plant, const State& x) {
  const JointPair::Inertia m = plant.mass_matrix(x[2]);
  return 0.5 * (m.m11 * x[1] * x[1] + 2.0 * m.m12 * x[1] * x[3] + m.m22 * x[3] * x[3]);
}

// Potential energy whose gradient is the documented G: g4 sin q4 + g5 sin(q4 + q5).
double potential_energy(const JointPairParams& p, const State& x) {
  return p.gravity_4 * std::sin(x[0]) + p.gravity_5 * std::sin(x[0] + x[2]);
}

JointPairParams frictionless(JointPairParams p = {}) {
  p.friction_coulomb_4 = p.friction_coulomb_5 = 0.0;
  p.friction_static_4 = p.friction_static_5 = 0.0;
  p.friction_viscous_4 = p.friction_viscous_5 = 0.0;
  return p;
}

State acceleration_of(const JointPair& plant, const State& x, const Torque& u) {
  State d{};
  plant.derivative(0.0, x, u, d);
  return d;
}

// --- Interface --------------------------------------------------------------------------

TEST(JointPair, ChannelsStateAndInitialState) {
  JointPairParams p;
  p.q0_4 = 0.25;
  p.q0_5 = -0.5;
  JointPair plant(p);
  EXPECT_EQ(plant.channels(), 2);
  EXPECT_EQ(plant.channel_name(0), "joint4");
  EXPECT_EQ(plant.channel_name(1), "joint5");
  EXPECT_THROW(plant.channel_name(2), std::out_of_range);
  EXPECT_THROW(plant.nominal_b(-1), std::out_of_range);
  EXPECT_EQ(plant.state_size(), 4u);
  EXPECT_EQ(plant.initial_state(), (std::vector<double>{0.25, 0.0, -0.5, 0.0}));
  State dx{};
  const std::array<double, 3> bad_x{};
  EXPECT_THROW(plant.derivative(0.0, bad_x, Torque{}, dx), std::invalid_argument);
}

TEST(JointPair, NominalGainIsTheInverseDiagonalInertiaAtZero) {
  const JointPairParams p;
  const JointPair plant(p);
  EXPECT_DOUBLE_EQ(plant.nominal_b(0),
                   1.0 / (p.inertia_11 + p.rotor_inertia_4 + 2.0 * p.inertia_12));
  EXPECT_DOUBLE_EQ(plant.nominal_b(1), 1.0 / (p.inertia_22 + p.rotor_inertia_5));
}

// --- Mechanics --------------------------------------------------------------------------

TEST(JointPair, InertiaIsPositiveDefiniteForEveryQ5) {
  JointPairParams tight;  // close to the positive-definiteness boundary
  tight.inertia_12 = 0.09;
  ASSERT_FALSE(tight.validate()) << to_string(tight.validate());
  for (const JointPairParams& p : {JointPairParams{}, tight}) {
    const JointPair plant(p);
    for (int i = 0; i <= 3600; ++i) {
      const double q5 = -2.0 * kPi + 4.0 * kPi * i / 3600.0;
      const JointPair::Inertia m = plant.mass_matrix(q5);
      // Both eigenvalues of the symmetric 2x2 matrix are positive.
      const double mean = 0.5 * (m.m11 + m.m22);
      const double radius = std::hypot(0.5 * (m.m11 - m.m22), m.m12);
      EXPECT_GT(mean - radius, 0.0) << "q5 = " << q5;
    }
  }
}

// With no friction, no gravity and no torque, 0.5 q'^T M q' is a constant of the motion; the
// RK4 drift must fall by about 2^4 a halving of the step.
TEST(JointPair, KineticEnergyIsConservedWithoutFrictionGravityAndTorque) {
  JointPairParams p = frictionless();
  p.gravity_4 = p.gravity_5 = 0.0;
  const JointPair plant(p);
  const State x0{0.1, 4.0, 0.4, -7.0};
  const double e0 = kinetic_energy(plant, x0);
  double previous_drift = kInf;
  for (double h : {1e-2, 5e-3, 2.5e-3, 1.25e-3}) {
    State x = x0;
    double drift = 0.0;
    const int n = static_cast<int>(std::lround(4.0 / h));
    for (int k = 0; k < n; ++k) {
      x = rk4_step(plant, x, {0.0, 0.0}, h);
      drift = std::max(drift, std::abs(kinetic_energy(plant, x) - e0) / e0);
    }
    EXPECT_LT(drift, 1e-4) << "h = " << h;
    EXPECT_LT(drift, previous_drift / 8.0) << "h = " << h;
    previous_drift = drift;
  }
}

// Gravity on: kinetic plus potential energy is conserved, so G is the gradient of the
// documented potential.
TEST(JointPair, TotalEnergyIsConservedWithGravityAndNoFriction) {
  const JointPairParams p = frictionless();
  const JointPair plant(p);
  State x{0.3, 0.0, -0.7, 1.0};
  const double e0 = kinetic_energy(plant, x) + potential_energy(p, x);
  double drift = 0.0;
  for (int k = 0; k < 4000; ++k) {
    x = rk4_step(plant, x, {0.0, 0.0}, 5e-4);
    drift = std::max(drift, std::abs(kinetic_energy(plant, x) + potential_energy(p, x) - e0));
  }
  EXPECT_LT(drift, 1e-8 * (p.gravity_4 + p.gravity_5));
}

// Pointwise power balance: d/dt (KE + PE) = q'^T (tau_applied - tau_f(q')), with M' taken by
// finite differences of mass_matrix() and q'' from derivative().
TEST(JointPair, PowerBalanceHoldsWithFrictionAndTorque) {
  const JointPairParams p;
  const JointPair plant(p);
  const State states[] = {{0.1, 0.3, 0.5, -0.2}, {-1.0, -0.05, 2.5, 0.4}, {2.0, 1.2, -1.3, 0.9}};
  const Torque torques[] = {{1.0, -2.0}, {40.0, -3.0}, {-5.0, 25.0}};
  for (const State& x : states) {
    for (const Torque& u : torques) {
      const State d = acceleration_of(plant, x, u);
      const JointPair::Inertia m = plant.mass_matrix(x[2]);
      const double eps = 1e-6;
      const JointPair::Inertia mp = plant.mass_matrix(x[2] + eps);
      const JointPair::Inertia mm = plant.mass_matrix(x[2] - eps);
      const double dm11 = (mp.m11 - mm.m11) / (2 * eps) * x[3];
      const double dm12 = (mp.m12 - mm.m12) / (2 * eps) * x[3];
      const double dm22 = (mp.m22 - mm.m22) / (2 * eps) * x[3];
      const double v4 = x[1], v5 = x[3], a4 = d[1], a5 = d[3];
      const double dke = v4 * (m.m11 * a4 + m.m12 * a5) + v5 * (m.m12 * a4 + m.m22 * a5) +
                         0.5 * (dm11 * v4 * v4 + 2.0 * dm12 * v4 * v5 + dm22 * v5 * v5);
      const double dpe =
          p.gravity_4 * std::cos(x[0]) * v4 + p.gravity_5 * std::cos(x[0] + x[2]) * (v4 + v5);
      const double power = v4 * (plant.applied_torque(0, u[0]) - plant.friction_torque(0, v4)) +
                           v5 * (plant.applied_torque(1, u[1]) - plant.friction_torque(1, v5));
      EXPECT_NEAR(dke + dpe, power, 1e-7 * (1.0 + std::abs(power)));
    }
  }
}

// Joint 5 moving with joint 4's torque zero accelerates joint 4 (the paper's disturbance);
// without the inertial coupling terms it does not.
TEST(JointPair, Joint5MovingDisturbsJoint4OnlyThroughTheCoupling) {
  JointPairParams p;
  p.gravity_4 = p.gravity_5 = 0.0;  // gravity through cos(q4 + q5) couples too; isolate inertia
  const State still{0.2, 0.0, 0.6, 0.0};
  const State moving{0.2, 0.0, 0.6, 1.5};
  const Torque drive5{0.0, 5.0};
  {
    const JointPair plant(p);
    EXPECT_EQ(acceleration_of(plant, still, {0.0, 0.0})[1], 0.0);
    EXPECT_GT(std::abs(acceleration_of(plant, still, drive5)[1]), 1.0);       // through M12
    EXPECT_GT(std::abs(acceleration_of(plant, moving, {0.0, 0.0})[1]), 0.1);  // Coriolis
    EXPECT_GT(std::abs(acceleration_of(plant, moving, drive5)[1]), 1.0);
  }
  p.inertia_12 = 0.0;
  p.inertia_22 = 0.0;
  {
    const JointPair plant(p);
    for (const State& x : {still, moving, State{1.0, 0.0, -2.0, -3.0}})
      for (const Torque& u : {Torque{0.0, 0.0}, drive5, Torque{0.0, -100.0}})
        EXPECT_EQ(acceleration_of(plant, x, u)[1], 0.0);
    // Joint 5 itself still moves.
    EXPECT_GT(acceleration_of(plant, still, drive5)[3], 1.0);
  }
}

// --- Friction and torque limits ---------------------------------------------------------

TEST(JointPair, StribeckFrictionTendsToStaticAtRestAndCoulombPlusViscousWhenFast) {
  JointPairParams p;
  p.friction_smoothing_4 = p.friction_smoothing_5 = 1e-12;  // sign(v) for every v used here
  const JointPair plant(p);
  for (int c = 0; c < 2; ++c) {
    const double fc = c == 0 ? p.friction_coulomb_4 : p.friction_coulomb_5;
    const double fs = c == 0 ? p.friction_static_4 : p.friction_static_5;
    const double vs = c == 0 ? p.stribeck_velocity_4 : p.stribeck_velocity_5;
    const double fv = c == 0 ? p.friction_viscous_4 : p.friction_viscous_5;
    double previous_gap = kInf;
    for (double v : {1e-2 * vs, 1e-3 * vs, 1e-4 * vs, 1e-6 * vs}) {
      const double gap = std::abs(plant.friction_torque(c, v) - fs);
      EXPECT_LT(gap, previous_gap);
      previous_gap = gap;
    }
    EXPECT_NEAR(plant.friction_torque(c, 1e-6 * vs), fs, 1e-6 * fs);
    EXPECT_NEAR(plant.friction_torque(c, -1e-6 * vs), -fs, 1e-6 * fs);
    for (double v : {20.0 * vs, 100.0 * vs}) {
      EXPECT_NEAR(plant.friction_torque(c, v), fc + fv * v, 1e-12 * (fc + fv * v));
      EXPECT_NEAR(plant.friction_torque(c, -v), -(fc + fv * v), 1e-12 * (fc + fv * v));
    }
  }
  // The default smoothing makes it continuous through zero (no jump for RK4).
  const JointPair smooth{JointPairParams{}};
  EXPECT_EQ(smooth.friction_torque(0, 0.0), 0.0);
  EXPECT_LT(std::abs(smooth.friction_torque(0, 1e-9)), 1e-6);
  EXPECT_LT(std::abs(smooth.friction_torque(1, -1e-9)), 1e-6);
}

TEST(JointPair, TorqueIsClampedToItsLimitInsideDerivative) {
  const JointPairParams p;
  const JointPair plant(p);
  EXPECT_EQ(plant.applied_torque(0, 1e6), p.torque_max_4);
  EXPECT_EQ(plant.applied_torque(0, -1e6), -p.torque_max_4);
  EXPECT_EQ(plant.applied_torque(1, 1e6), p.torque_max_5);
  EXPECT_EQ(plant.applied_torque(1, 3.0), 3.0);
  const State x{0.1, 0.2, -0.3, 0.05};
  EXPECT_EQ(acceleration_of(plant, x, {1e6, -1e6}),
            acceleration_of(plant, x, {p.torque_max_4, -p.torque_max_5}));
  EXPECT_NE(acceleration_of(plant, x, {0.9 * p.torque_max_4, 0.0}),
            acceleration_of(plant, x, {p.torque_max_4, 0.0}));
  // Inside the limits the acceleration is affine in u: the input matrix is M^-1.
  const State a0 = acceleration_of(plant, x, {0.0, 0.0});
  const State a1 = acceleration_of(plant, x, {1.0, 0.0});
  const JointPair::Inertia m = plant.mass_matrix(x[2]);
  const double det = m.m11 * m.m22 - m.m12 * m.m12;
  EXPECT_NEAR(a1[1] - a0[1], m.m22 / det, 1e-9);
  EXPECT_NEAR(a1[3] - a0[3], -m.m12 / det, 1e-9);
}

// --- Sensors ----------------------------------------------------------------------------

// The encoders and the noise are the sensor layer's (tests/sim/instruments_test.cpp): the
// plant itself reports the truth.
TEST(JointPair, TheSensorsReadTheTruthTheLayerQuantises) {
  JointPair plant{JointPairParams{}};
  const State x{0.3141, -0.02, -1.234567, 0.75};
  for (int k = 0; k < 10; ++k) {
    for (int c = 0; c < 2; ++c) {
      const auto i = static_cast<std::size_t>(2 * c);
      const ChannelSample s = plant.sample(c, 0.001 * k, x, Torque{1.0, -1.0});
      EXPECT_EQ(s.y, x[i]);
      EXPECT_EQ(s.y_dot, x[i + 1]);
      EXPECT_EQ(s.x1, x[i]);
      EXPECT_EQ(s.x1_dot, x[i + 1]);
      EXPECT_EQ(s.x2, x[i + 1]);
    }
  }
}

// --- The lumped disturbance -------------------------------------------------------------

// e3 = -(q_c'' - b_c u_c): q_c'' by a central difference of the velocity along the trajectory
// that derivative() generates (RK4 steps of +-delta from x with u held).
TEST(JointPair, E3IsMinusAccelerationLessNominalInput) {
  JointPair plant{JointPairParams{}};
  const State states[] = {{0.0, 0.0, 0.0, 0.0}, {0.4, 0.1, -0.8, -0.12}, {-1.2, -0.3, 2.0, 0.05}};
  const Torque torques[] = {{0.0, 0.0}, {5.0, -2.0}, {100.0, -100.0}};  // the last saturates
  for (const State& x : states) {
    for (const Torque& u : torques) {
      // Central differences with steps delta and delta / 2, Richardson-extrapolated: O(delta^4).
      constexpr double kDelta = 1e-6;  // q' moves far less than v_eps
      auto central = [&](double delta, std::size_t i) {
        return (rk4_step(plant, x, u, delta)[i] - rk4_step(plant, x, u, -delta)[i]) / (2 * delta);
      };
      for (int c = 0; c < 2; ++c) {
        const auto i = static_cast<std::size_t>(2 * c + 1);
        const double acc = (4.0 * central(0.5 * kDelta, i) - central(kDelta, i)) / 3.0;
        const double u_applied = std::clamp(u[static_cast<std::size_t>(c)], -(c == 0 ? 30.0 : 15.0),
                                            c == 0 ? 30.0 : 15.0);
        const double expected = -(acc - plant.nominal_b(c) * u_applied);
        const ChannelSample s = plant.sample(c, 0.0, x, u);
        EXPECT_NEAR(s.e3, expected, 1e-6 * (1.0 + std::abs(expected)))
            << "channel " << c << " u = " << u[0] << ", " << u[1];
      }
    }
  }
  // Empty u_prev means zero torques.
  const State x = states[1];
  EXPECT_EQ(plant.sample(0, 0.0, x, {}).e3, plant.sample(0, 0.0, x, Torque{0.0, 0.0}).e3);
}

// --- Defaults: the paper's reference is trackable inside the torque limits ---------------

// PD plus feed-forward (nominal gravity and xd'' / b_c, no friction or coupling model) at
// 1 kHz, zero-order hold, one RK4 step a sample, three periods of xd = (pi/6) sin(t/4).
TEST(JointPair, DefaultsTrackThePaperReferenceWithinTheTorqueLimits) {
  const JointPairParams p;
  JointPair plant(p);
  ASSERT_GT(plant.max_stable_step(), 1e-3);
  constexpr double kT = 1e-3;
  const double period = 8.0 * kPi;
  const int n = static_cast<int>(std::lround(3.0 * period / kT));
  const double kp[2] = {300.0, 150.0}, kd[2] = {30.0, 15.0};
  const double limit[2] = {p.torque_max_4, p.torque_max_5};
  std::vector<double> xs = plant.initial_state();
  State x{xs[0], xs[1], xs[2], xs[3]};
  Torque u{0.0, 0.0};
  double u_peak[2] = {0.0, 0.0}, e_peak_third[2] = {0.0, 0.0};
  for (int k = 0; k < n; ++k) {
    const double t = k * kT;
    const double xd = kPi / 6.0 * std::sin(t / 4.0);
    const double xd_dot = kPi / 24.0 * std::cos(t / 4.0);
    const double xd_ddot = -kPi / 96.0 * std::sin(t / 4.0);
    Torque next{};
    for (int c = 0; c < 2; ++c) {
      const ChannelSample s = plant.sample(c, t, x, u);
      const double e = xd - s.y, e_dot = xd_dot - s.y_dot;
      const double ff = plant.gravity_torque(c, xd, xd) + xd_ddot / plant.nominal_b(c);
      next[static_cast<std::size_t>(c)] = ff + kp[c] * e + kd[c] * e_dot;
      u_peak[c] = std::max(u_peak[c], std::abs(next[static_cast<std::size_t>(c)]));
      if (t >= 2.0 * period) e_peak_third[c] = std::max(e_peak_third[c], std::abs(xd - s.x1));
    }
    u = next;
    x = rk4_step(plant, x, u, kT);
  }
  for (int c = 0; c < 2; ++c) {
    EXPECT_LT(u_peak[c], 0.5 * limit[c]) << "channel " << c;
    EXPECT_LT(e_peak_third[c], 0.01) << "channel " << c;  // 0.57 degrees
  }
}

// max_stable_step(): below it the friction-dominated motion near rest decays for every q5;
// just above it some configuration rings.
TEST(JointPair, Rk4StepLimitSeparatesDecayFromRinging) {
  JointPairParams p;
  p.gravity_4 = p.gravity_5 = 0.0;
  const JointPair plant(p);
  const double h_max = plant.max_stable_step();
  ASSERT_TRUE(std::isfinite(h_max));
  auto residual = [&](double h, double q5) {
    State x{0.0, 0.3 * p.friction_smoothing_4, q5, -0.2 * p.friction_smoothing_5};
    for (int k = 0; k < 3000; ++k) x = rk4_step(plant, x, {0.0, 0.0}, h);
    return std::max(std::abs(x[1]), std::abs(x[3]));
  };
  bool rings = false;
  for (int i = 0; i <= 64; ++i) {
    const double q5 = kPi * i / 64.0;
    EXPECT_LT(residual(0.95 * h_max, q5), 1e-9) << "q5 = " << q5;
    rings = rings || residual(1.05 * h_max, q5) > 1e-6;
  }
  EXPECT_TRUE(rings);
  EXPECT_EQ(JointPair(frictionless()).max_stable_step(), kInf);
}

// --- Parameters -------------------------------------------------------------------------

std::string value_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The descriptor's fields as one list: key, member, unit, doc and allowed range.
struct FieldRow {
  const char* key;
  double JointPairParams::*member;
  const char* unit;
  const char* allowed;
  const char* doc;
};
std::vector<FieldRow> joint_pair_fields() {
  std::vector<FieldRow> out;
  for_each_field<JointPairParams>([&](const auto& f) {
    out.push_back({f.name, f.member, f.unit, domain_text(f.domain), f.doc});
  });
  return out;
}

TEST(JointPairParams, DefaultsAreValidAndTheFieldListIsComplete) {
  EXPECT_FALSE(JointPairParams{}.validate());
  const auto fields = joint_pair_fields();
  EXPECT_EQ(fields.size() * sizeof(double), sizeof(JointPairParams));
  std::set<std::string> keys;
  JointPairParams marked;
  for (std::size_t i = 0; i < fields.size(); ++i) marked.*(fields[i].member) = double(i) + 0.5;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const FieldRow& f = fields[i];
    EXPECT_TRUE(keys.insert(f.key).second) << f.key;
    EXPECT_EQ(marked.*(f.member), double(i) + 0.5) << f.key << ": member listed twice";
    EXPECT_GT(std::string(f.unit).size(), 0u) << f.key;
    EXPECT_GT(std::string(f.doc).size(), 10u) << f.key;
    for (char ch : std::string(f.key))
      EXPECT_TRUE((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_') << f.key;
  }
}

// Every field rejects NaN and infinities, and negative (and for (0, inf) zero) values where
// its range excludes them; the error and the constructor's message name the key.
TEST(JointPairParams, EveryBadValueIsRejectedWithItsKey) {
  int checked = 0;
  for (const FieldRow& f : joint_pair_fields()) {
    const std::string allowed = f.allowed;
    std::vector<double> bad = {kNan, kInf, -kInf};
    if (allowed == "[0, inf)") bad.insert(bad.end(), {-1.0, -1e-12});
    if (allowed == "(0, inf)") bad.insert(bad.end(), {-1.0, 0.0});
    if (f.key == std::string("seed")) bad.insert(bad.end(), {-1.0, 0.5, 1e300});
    for (double v : bad) {
      JointPairParams p;
      p.*(f.member) = v;
      const ParamError e = p.validate();
      ASSERT_TRUE(e) << f.key << " = " << v;
      EXPECT_STREQ(e.name, f.key);
      EXPECT_STREQ(e.owner, "joint-pair");
      EXPECT_EQ(std::string(e.allowed), allowed);
      const std::string expected = std::string("joint-pair: ") + f.key + " = " + value_text(v) +
                                   " is outside the allowed range " + allowed;
      EXPECT_EQ(to_string(e), expected);
      try {
        JointPair plant(p);
        ADD_FAILURE() << "no exception for " << expected;
      } catch (const std::invalid_argument& ex) {
        EXPECT_EQ(std::string(ex.what()), expected);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(JointPairParams, AnInertiaThatIsNotPositiveDefiniteIsRejected) {
  JointPairParams p;
  p.inertia_12 = 0.2;  // det M < 0 at q5 = pi
  const ParamError e = p.validate();
  ASSERT_TRUE(e);
  EXPECT_STREQ(e.name, "inertia_11");
  EXPECT_NE(std::string(e.allowed).find("positive definite"), std::string::npos);
  EXPECT_THROW(JointPair{p}, std::invalid_argument);
  // The check is sharp at the boundary det M(pi) = 0.
  p = {};
  p.inertia_12 = 0.15;
  p.inertia_11 = (p.inertia_22 * p.inertia_22 + p.inertia_12 * p.inertia_12 +
                  2.0 * p.inertia_12 * p.rotor_inertia_5) /
                     (p.inertia_22 + p.rotor_inertia_5) -
                 p.rotor_inertia_4 - 1e-9;
  EXPECT_TRUE(p.validate());
  p.inertia_11 += 2e-9;
  EXPECT_FALSE(p.validate());
}

}  // namespace
}  // namespace adrcsm::sim
