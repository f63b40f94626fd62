// adrcsm simulator: "joint-pair", a SIMULATED stand-in for the paper's robot joints.
//
// Zhang et al. (2022), section 4.2, ran joints 4 and 5 of a six-joint arm with harmonic
// drives, torque sensors and encoders; joint 5 moving acts on joint 4 as a disturbance. That
// hardware is not available. This plant is a simulation standing in for it: two coupled
// rigid revolute joints in the planar two-link form, each driven through a harmonic drive
// with Stribeck friction, a torque limit and an encoder. It is not a model of the paper's
// robot, and no parameter below was identified from it (the paper gives none).
//
//   M(q) q'' + C(q, q') q' + G(q) + tau_f(q') = clamp(u, -tau_max, tau_max),  q = (q4, q5)
//
//   M = [ a1 + J4 + 2 a2 cos q5    a3 + a2 cos q5 ]    a1 = inertia_11, a2 = inertia_12,
//       [ a3 + a2 cos q5           a3 + J5        ]    a3 = inertia_22, Jc = rotor_inertia_c
//   C q' = ( -a2 sin q5 (2 q4' q5' + q5'^2),  a2 sin q5 q4'^2 )    (Christoffel symbols of M)
//   G = ( g4 cos q4 + g5 cos(q4 + q5),  g5 cos(q4 + q5) )          (potential g4 sin q4 +
//                                                                   g5 sin(q4 + q5))
//   tau_f(v) = (Fc + (Fs - Fc) exp(-(v / vs)^2)) tanh(v / v_eps) + Fv v     (each joint)
//
// State x = (q4, q4', q5, q5'). Channel c (0 = "joint4", 1 = "joint5") in the paper's form:
// x1 = q_c, x2 = q_c', g = 0, x2' = h + b_c u_c with the nominal gain b_c = 1 / M_cc(q = 0),
// so h = q_c'' - b_c u_c (applied torques) and e3 = -h. docs/joint_pair.md has the details.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "adrcsm/describe.hpp"
#include "adrcsm/params.hpp"
#include "plant.hpp"

namespace adrcsm::sim {

/// Parameters of the simulated joint pair. Every field is a scenario-file key (see
/// Describe<JointPairParams>). Suffix _4 is joint 4 (channel 0), _5 is joint 5 (channel 1). Link
/// values come from a notional two-link segment (link 1: 3 kg, centre of mass 0.1 m, length
/// 0.2 m, 0.02 kg m^2 about its centre; link 2 with payload: 2 kg, centre of mass 0.1 m,
/// 0.01 kg m^2), drive values are typical of a small arm joint with a 100:1 strain-wave gear.
/// None is identified from the paper's robot; the paper gives no values.
struct JointPairParams {
  // --- Rigid-body inertia: the planar two-link form (link side of the gears).
  /// a1 [kg m^2], [0, inf): I1 + I2 + m1 lc1^2 + m2 (l1^2 + lc2^2) of the notional links.
  /// Typical value, not identified from the paper's robot.
  double inertia_11 = 0.16;
  /// a2 [kg m^2], [0, inf): m2 l1 lc2, the coupling through cos q5. Typical value, not
  /// identified from the paper's robot. 0 with inertia_22 = 0 removes all inertial coupling.
  double inertia_12 = 0.04;
  /// a3 [kg m^2], [0, inf): I2 + m2 lc2^2, link 2 about the joint-5 axis; also the constant
  /// off-diagonal coupling. Typical value, not identified from the paper's robot.
  double inertia_22 = 0.03;
  /// J4 [kg m^2], (0, inf): motor rotor and wave generator reflected through the gear,
  /// N^2 Jm = 100^2 * 1.5e-5. Typical value, not identified from the paper's robot.
  double rotor_inertia_4 = 0.15;
  /// J5 [kg m^2], (0, inf): N^2 Jm = 100^2 * 1.0e-5. Typical value, not identified from the
  /// paper's robot.
  double rotor_inertia_5 = 0.10;
  // (Cross-field: M(q) must be positive definite for every q5; validate() checks
  //  (a1 + J4)(a3 + J5) - a3^2 - a2^2 - 2 a2 J5 > 0 and names inertia_11 if not.)

  // --- Gravity (q measured from the horizontal; 0 turns a term off). Default on.
  /// g4 [N m], [0, inf): (m1 lc1 + m2 l1) * 9.81 = 0.7 kg m * 9.81 m/s^2 of the notional
  /// links. Typical value, not identified from the paper's robot.
  double gravity_4 = 6.867;
  /// g5 [N m], [0, inf): m2 lc2 * 9.81 = 0.2 kg m * 9.81 m/s^2. Typical value, not
  /// identified from the paper's robot.
  double gravity_5 = 1.962;

  // --- Harmonic-drive friction at the output, per joint.
  /// Fc [N m], [0, inf): Coulomb (sliding) level, a few percent of a size-17 100:1 gear's
  /// rated torque. Typical value, not identified from the paper's robot.
  double friction_coulomb_4 = 0.8;
  /// Fc [N m], [0, inf). Typical value (smaller gear), not identified from the paper's robot.
  double friction_coulomb_5 = 0.5;
  /// Fs [N m], [0, inf): static (breakaway) level, 1.5 Fc. Usually Fs >= Fc (not enforced).
  /// Typical value, not identified from the paper's robot.
  double friction_static_4 = 1.2;
  /// Fs [N m], [0, inf): 1.5 Fc. Typical value, not identified from the paper's robot.
  double friction_static_5 = 0.75;
  /// vs [rad/s], (0, inf): Stribeck velocity at the output (about 2 rad/s at the motor).
  /// Typical value, not identified from the paper's robot.
  double stribeck_velocity_4 = 0.02;
  /// vs [rad/s], (0, inf). Typical value, not identified from the paper's robot.
  double stribeck_velocity_5 = 0.02;
  /// Fv [N m s/rad], [0, inf): viscous coefficient at the output (1e-4 N m s/rad at the
  /// motor times N^2). Typical value, not identified from the paper's robot.
  double friction_viscous_4 = 1.0;
  /// Fv [N m s/rad], [0, inf). Typical value, not identified from the paper's robot.
  double friction_viscous_5 = 0.6;
  /// v_eps [rad/s], (0, inf): width of tanh(v / v_eps), the smooth sign (a numerical choice
  /// of this project, not a measured value). Small next to vs, large enough for RK4 at 1 ms:
  /// see JointPair::max_stable_step().
  double friction_smoothing_4 = 0.005;
  /// v_eps [rad/s], (0, inf). Numerical choice of this project.
  double friction_smoothing_5 = 0.005;

  // --- Actuator torque limits: the applied torque is clamp(u, -tau_max, tau_max).
  /// tau_max [N m], (0, inf): motor peak torque times 100 times gear efficiency, below the
  /// gear's repeated peak torque. Typical value, not identified from the paper's robot.
  double torque_max_4 = 30.0;
  /// tau_max [N m], (0, inf). Typical value, not identified from the paper's robot.
  double torque_max_5 = 15.0;

  // The encoders and the measurement noise are the sensor layer's ([sensor.y] counts_per_rev,
  // [sensor.y_dot] noise, simulation.seed: sim/instruments.hpp), as for every plant.

  // --- Initial state x(0) = (q0_4, 0, q0_5, 0); the paper's x(0) = 0.
  /// q4(0) [rad], finite. From the paper (section 4.2: x(0) = 0).
  double q0_4 = 0.0;
  /// q5(0) [rad], finite. From the paper (section 4.2: x(0) = 0).
  double q0_5 = 0.0;

  /// Empty, or the first bad field (in Describe<JointPairParams> order) with owner "joint-pair".
  ParamError validate() const noexcept;
};

}  // namespace adrcsm::sim

namespace adrcsm {

/// The scenario keys of JointPairParams, in declaration (and validation) order.
template <>
struct Describe<sim::JointPairParams>
    : Names<"joint-pair", "joint-pair",
            "simulated pair of coupled robot joints (docs/joint_pair.md)"> {
  using P = sim::JointPairParams;  ///< the described struct
  /// Why the keys of kMoved went: the error of each says this, then where it went.
  static constexpr const char* kMovedWhy =
      "moved to the sensor layer, the same for every plant and both joints";
  /// Keys of earlier versions, each with where it went: an error that says so.
  static constexpr std::pair<const char*, const char*> kMoved[] = {
      {"encoder_counts_4", "[sensor.y] counts_per_rev"},
      {"encoder_counts_5", "[sensor.y] counts_per_rev"},
      {"noise_position_4", "[sensor.y] noise"},
      {"noise_position_5", "[sensor.y] noise"},
      {"noise_velocity_4", "[sensor.y_dot] noise"},
      {"noise_velocity_5", "[sensor.y_dot] noise"},
      {"seed", "[simulation] seed"}};
  static constexpr auto kFields = std::tuple{
      number_field("inertia_11", &P::inertia_11, Domain::kNonNegative, "kg m^2",
                   "a1 = I1 + I2 + m1 lc1^2 + m2 (l1^2 + lc2^2) of the notional links; typical "
                   "value, not identified from the paper's robot"),
      number_field("inertia_12", &P::inertia_12, Domain::kNonNegative, "kg m^2",
                   "a2 = m2 l1 lc2, coupling through cos q5; typical value, not identified from "
                   "the paper's robot"),
      number_field("inertia_22", &P::inertia_22, Domain::kNonNegative, "kg m^2",
                   "a3 = I2 + m2 lc2^2, link 2 about the joint-5 axis and the constant "
                   "off-diagonal term; typical value, not identified from the paper's robot"),
      number_field("rotor_inertia_4", &P::rotor_inertia_4, Domain::kPositive, "kg m^2",
                   "joint-4 motor rotor and wave generator reflected through the 100:1 gear (100^2 "
                   "* 1.5e-5); typical value, not identified from the paper's robot"),
      number_field("rotor_inertia_5", &P::rotor_inertia_5, Domain::kPositive, "kg m^2",
                   "joint-5 motor rotor and wave generator reflected through the 100:1 gear (100^2 "
                   "* 1.0e-5); typical value, not identified from the paper's robot"),
      number_field("gravity_4", &P::gravity_4, Domain::kNonNegative, "N m",
                   "g4 in G4 = g4 cos q4 + g5 cos(q4 + q5): (m1 lc1 + m2 l1) 9.81 of the notional "
                   "links, 0 = off; typical value, not identified from the paper's robot"),
      number_field("gravity_5", &P::gravity_5, Domain::kNonNegative, "N m",
                   "g5 in G = (..., g5 cos(q4 + q5)): m2 lc2 9.81 of the notional links, 0 = off; "
                   "typical value, not identified from the paper's robot"),
      number_field("friction_coulomb_4", &P::friction_coulomb_4, Domain::kNonNegative, "N m",
                   "joint-4 Coulomb friction Fc at the output; typical value for a 100:1 "
                   "strain-wave gear, not identified from the paper's robot"),
      number_field("friction_coulomb_5", &P::friction_coulomb_5, Domain::kNonNegative, "N m",
                   "joint-5 Coulomb friction Fc at the output; typical value for a 100:1 "
                   "strain-wave gear, not identified from the paper's robot"),
      number_field("friction_static_4", &P::friction_static_4, Domain::kNonNegative, "N m",
                   "joint-4 static (breakaway) friction Fs, 1.5 Fc; typical value, not identified "
                   "from the paper's robot"),
      number_field("friction_static_5", &P::friction_static_5, Domain::kNonNegative, "N m",
                   "joint-5 static (breakaway) friction Fs, 1.5 Fc; typical value, not identified "
                   "from the paper's robot"),
      number_field("stribeck_velocity_4", &P::stribeck_velocity_4, Domain::kPositive, "rad/s",
                   "joint-4 Stribeck velocity vs at the output; typical value, not identified from "
                   "the paper's robot"),
      number_field("stribeck_velocity_5", &P::stribeck_velocity_5, Domain::kPositive, "rad/s",
                   "joint-5 Stribeck velocity vs at the output; typical value, not identified from "
                   "the paper's robot"),
      number_field("friction_viscous_4", &P::friction_viscous_4, Domain::kNonNegative, "N m s/rad",
                   "joint-4 viscous friction Fv at the output; typical value, not identified from "
                   "the paper's robot"),
      number_field("friction_viscous_5", &P::friction_viscous_5, Domain::kNonNegative, "N m s/rad",
                   "joint-5 viscous friction Fv at the output; typical value, not identified from "
                   "the paper's robot"),
      number_field("friction_smoothing_4", &P::friction_smoothing_4, Domain::kPositive, "rad/s",
                   "joint-4 width v_eps of the smooth sign tanh(v / v_eps); numerical choice of "
                   "this project (RK4-stable at 1 ms with the defaults)"),
      number_field("friction_smoothing_5", &P::friction_smoothing_5, Domain::kPositive, "rad/s",
                   "joint-5 width v_eps of the smooth sign tanh(v / v_eps); numerical choice of "
                   "this project (RK4-stable at 1 ms with the defaults)"),
      number_field("torque_max_4", &P::torque_max_4, Domain::kPositive, "N m",
                   "joint-4 torque limit, applied torque = clamp(u, -tau_max, tau_max); typical "
                   "value, not identified from the paper's robot"),
      number_field("torque_max_5", &P::torque_max_5, Domain::kPositive, "N m",
                   "joint-5 torque limit, applied torque = clamp(u, -tau_max, tau_max); typical "
                   "value, not identified from the paper's robot"),
      number_field("q0_4", &P::q0_4, Domain::kFinite, "rad",
                   "initial q4; the paper's x(0) = 0 (section 4.2)"),
      number_field("q0_5", &P::q0_5, Domain::kFinite, "rad",
                   "initial q5; the paper's x(0) = 0 (section 4.2)")};
};
static_assert(std::tuple_size_v<decltype(Describe<sim::JointPairParams>::kFields)> *
                      sizeof(double) ==
                  sizeof(sim::JointPairParams),
              "the descriptor lists every field of JointPairParams");

}  // namespace adrcsm

namespace adrcsm::sim {

/// The two joints as a Plant: channel 0 = "joint4", channel 1 = "joint5".
class JointPair final : public Plant {
 public:
  /// The symmetric inertia matrix at one q5.
  struct Inertia {
    double m11 = 0.0, m12 = 0.0, m22 = 0.0;
  };

  using Params = JointPairParams;  ///< its scenario keys
  /// Throws std::invalid_argument with to_string(p.validate()) on bad parameters.
  explicit JointPair(const JointPairParams& p);

  int channels() const override { return 2; }
  /// "joint4" or "joint5"; std::out_of_range for any other channel.
  std::string channel_name(int channel) const override;
  std::size_t state_size() const override { return 4; }
  /// (q0_4, 0, q0_5, 0).
  std::vector<double> initial_state() const override;

  /// dx = f(x, u): x and dx of size 4, u of size 2 (torques [N m], clamped here).
  /// std::invalid_argument on other sizes.
  void derivative(double t, std::span<const double> x, std::span<const double> u,
                  std::span<double> dx) const override;

  /// y = x1 = q_c, y_dot = x1_dot = x2 = q_c' (the sensor layer adds the encoder and the
  /// noise), e3 = -(q_c'' - b_c u_c) with q_c'' from derivative(t, x, u_prev) and u_c the
  /// applied (clamped) u_prev[c]. u_prev of size 2, or empty for zero torques.
  ChannelSample sample(int channel, double t, std::span<const double> x,
                       std::span<const double> u_prev) override;

  const JointPairParams& params() const noexcept { return params_; }

  /// Nominal input gain b_c = 1 / M_cc(q = 0) [rad/s^2 per N m]: 1 / (a1 + J4 + 2 a2) for
  /// joint 4, 1 / (a3 + J5) for joint 5.
  double nominal_b(int channel) const override;

  /// M at the given q5 (M does not depend on q4).
  Inertia mass_matrix(double q5) const noexcept;
  /// Gravity torque G(q) of one channel [N m].
  double gravity_torque(int channel, double q4, double q5) const;
  /// Friction torque tau_f(v) of one channel's harmonic drive [N m].
  double friction_torque(int channel, double v) const;
  /// clamp(u, -tau_max_c, tau_max_c) [N m].
  double applied_torque(int channel, double u) const;

  /// Largest classic-RK4 step that is stable for the stiffest part of the model: the
  /// friction slope Fs / v_eps + Fv at rest, linearised, over every q5 [s]. A simulation
  /// step above it rings near zero velocity. Infinite without friction.
  double max_stable_step() const override { return rk4_step_limit_; }

 private:
  static void check_channel(int channel);

  JointPairParams params_;
  double rk4_step_limit_;
};

}  // namespace adrcsm::sim
