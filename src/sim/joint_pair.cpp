// adrcsm simulator: "joint-pair", a simulated stand-in for the paper's robot joints 4 and 5.
// See joint_pair.hpp for the model and docs/joint_pair.md for the parameters' sources.
#include "joint_pair.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "random.hpp"

namespace adrcsm::sim {
namespace {

constexpr const char* kOwner = "joint-pair";
constexpr const char* kInertiaAllowed =
    "M(q) positive definite for all q5: (inertia_11 + rotor_inertia_4) (inertia_22 + "
    "rotor_inertia_5) - inertia_22^2 - inertia_12^2 - 2 inertia_12 rotor_inertia_5 > 0";

// (a1 + J4)(a3 + J5) - a3^2 - a2^2 - 2 a2 J5: the smallest det M over q5 (det M is concave in
// cos q5, so its minimum over [-1, 1] is at cos q5 = -1 for a2 >= 0).
double min_det(const JointPairParams& p) {
  const double a = p.inertia_11 + p.rotor_inertia_4;
  const double d = p.inertia_22 + p.rotor_inertia_5;
  return a * d - p.inertia_22 * p.inertia_22 - p.inertia_12 * p.inertia_12 -
         2.0 * p.inertia_12 * p.rotor_inertia_5;
}

// Real-axis stability bound of classic RK4: |1 + z + z^2/2 + z^3/6 + z^4/24| <= 1 for
// z in [-2.785293563405282, 0].
constexpr double kRk4RealBound = 2.785293563405282;

double compute_rk4_step_limit(const JointPair& plant, const JointPairParams& p) {
  // Linearised at rest: M v' = -diag(k4, k5) v, k = tau_f'(0) = Fs / v_eps + Fv.
  const double k4 = p.friction_static_4 / p.friction_smoothing_4 + p.friction_viscous_4;
  const double k5 = p.friction_static_5 / p.friction_smoothing_5 + p.friction_viscous_5;
  double lambda_max = 0.0;
  constexpr int kGrid = 2000;
  for (int i = 0; i <= kGrid; ++i) {
    const double q5 = std::numbers::pi * static_cast<double>(i) / kGrid;
    const JointPair::Inertia m = plant.mass_matrix(q5);
    // Largest root of det(K - lambda M) = 0.
    const double det = m.m11 * m.m22 - m.m12 * m.m12;
    const double tr = k4 * m.m22 + k5 * m.m11;
    const double disc = std::max(0.0, tr * tr - 4.0 * det * k4 * k5);
    lambda_max = std::max(lambda_max, (tr + std::sqrt(disc)) / (2.0 * det));
  }
  return lambda_max > 0.0 ? kRk4RealBound / lambda_max : std::numeric_limits<double>::infinity();
}

}  // namespace

ParamError JointPairParams::validate() const noexcept {
  if (ParamError e = validate_fields(*this)) return e;
  if (!(min_det(*this) > 0.0)) return {kOwner, "inertia_11", inertia_11, kInertiaAllowed};
  return {};
}

JointPair::JointPair(const JointPairParams& p) : params_(p), rk4_step_limit_(0.0) {
  enforce(p.validate());
  rk4_step_limit_ = compute_rk4_step_limit(*this, params_);
}

void JointPair::check_channel(int channel) {
  if (channel != 0 && channel != 1)
    throw std::out_of_range("joint-pair: channel " + std::to_string(channel) +
                            " does not exist (0 = joint4, 1 = joint5)");
}

std::string JointPair::channel_name(int channel) const {
  check_channel(channel);
  return channel == 0 ? "joint4" : "joint5";
}

std::vector<double> JointPair::initial_state() const {
  return {params_.q0_4, 0.0, params_.q0_5, 0.0};
}

JointPair::Inertia JointPair::mass_matrix(double q5) const noexcept {
  const JointPairParams& p = params_;
  const double c = std::cos(q5);
  return {p.inertia_11 + p.rotor_inertia_4 + 2.0 * p.inertia_12 * c,
          p.inertia_22 + p.inertia_12 * c, p.inertia_22 + p.rotor_inertia_5};
}

double JointPair::gravity_torque(int channel, double q4, double q5) const {
  check_channel(channel);
  const double g5 = params_.gravity_5 * std::cos(q4 + q5);
  return channel == 0 ? params_.gravity_4 * std::cos(q4) + g5 : g5;
}

double JointPair::friction_torque(int channel, double v) const {
  check_channel(channel);
  const JointPairParams& p = params_;
  const bool j4 = channel == 0;
  const double fc = j4 ? p.friction_coulomb_4 : p.friction_coulomb_5;
  const double fs = j4 ? p.friction_static_4 : p.friction_static_5;
  const double vs = j4 ? p.stribeck_velocity_4 : p.stribeck_velocity_5;
  const double fv = j4 ? p.friction_viscous_4 : p.friction_viscous_5;
  const double ve = j4 ? p.friction_smoothing_4 : p.friction_smoothing_5;
  const double r = v / vs;
  return (fc + (fs - fc) * std::exp(-r * r)) * std::tanh(v / ve) + fv * v;
}

double JointPair::applied_torque(int channel, double u) const {
  check_channel(channel);
  const double limit = channel == 0 ? params_.torque_max_4 : params_.torque_max_5;
  return std::clamp(u, -limit, limit);
}

double JointPair::nominal_b(int channel) const {
  check_channel(channel);
  const Inertia m = mass_matrix(0.0);
  return 1.0 / (channel == 0 ? m.m11 : m.m22);
}

void JointPair::derivative(double /*t*/, std::span<const double> x, std::span<const double> u,
                           std::span<double> dx) const {
  if (x.size() != 4 || dx.size() != 4 || u.size() != 2)
    throw std::invalid_argument("joint-pair: derivative needs x and dx of size 4, u of size 2");
  const JointPairParams& p = params_;
  const double q4 = x[0], v4 = x[1], q5 = x[2], v5 = x[3];
  const Inertia m = mass_matrix(q5);
  const double s5 = std::sin(q5);
  // Coriolis and centrifugal torques C(q, q') q' from the Christoffel symbols of M.
  const double c4 = -p.inertia_12 * s5 * (2.0 * v4 * v5 + v5 * v5);
  const double c5 = p.inertia_12 * s5 * v4 * v4;
  const double r4 =
      applied_torque(0, u[0]) - c4 - gravity_torque(0, q4, q5) - friction_torque(0, v4);
  const double r5 =
      applied_torque(1, u[1]) - c5 - gravity_torque(1, q4, q5) - friction_torque(1, v5);
  const double det = m.m11 * m.m22 - m.m12 * m.m12;
  dx[0] = v4;
  dx[1] = (m.m22 * r4 - m.m12 * r5) / det;
  dx[2] = v5;
  dx[3] = (m.m11 * r5 - m.m12 * r4) / det;
}

ChannelSample JointPair::sample(int channel, double t, std::span<const double> x,
                                std::span<const double> u_prev) {
  check_channel(channel);
  if (x.size() != 4) throw std::invalid_argument("joint-pair: sample needs x of size 4");
  if (!u_prev.empty() && u_prev.size() != 2)
    throw std::invalid_argument("joint-pair: sample needs u_prev of size 2 (or empty)");
  const std::array<double, 2> zero{0.0, 0.0};
  const std::span<const double> u = u_prev.empty() ? std::span<const double>(zero) : u_prev;
  std::array<double, 4> dx{};
  derivative(t, x, u, dx);

  const auto i = static_cast<std::size_t>(2 * channel);
  const double q = x[i], v = x[i + 1], acc = dx[i + 1];
  ChannelSample s;
  s.y = q;
  s.y_dot = v;
  s.x1 = q;
  s.x1_dot = v;  // g = 0: x1' = x2
  s.x2 = v;
  const double h =
      acc - nominal_b(channel) * applied_torque(channel, u[static_cast<std::size_t>(channel)]);
  s.e3 = -h;
  return s;
}

}  // namespace adrcsm::sim
