// adrcsm: LESO, the full-order linear extended state observer from the output alone, its parameters
// and their descriptor (observers.hpp has what every observer does).
#pragma once

#include <cmath>
#include <concepts>
#include <limits>

#include "../observer_base.hpp"

namespace adrcsm {

namespace detail {

/// g2(h) = int_0^1 exp(-h s) s^2 / 2 ds = (1 - exp(-h) (1 + h + h^2 / 2)) / h^3, h >= 0,
/// without the cancellation of that difference for small h (docs/maths.md, LESO).
template <std::floating_point T>
T leso_g2(T h) noexcept {
  if (h >= T(1)) return (T(1) - std::exp(-h) * (T(1) + h + h * h / T(2))) / (h * h * h);
  // sum_m (-h)^m / (2 m! (m + 3)): alternating, |terms| <= h^m / m!, h < 1.
  T sum = T(0), power = T(1);
  for (int m = 0; m < 40; ++m) {
    const T term = power / (T(2) * T(m + 3));
    sum += term;
    if (std::abs(term) <= std::numeric_limits<T>::epsilon() * std::abs(sum) * T(0.01)) break;
    power *= -h / T(m + 1);
  }
  return sum;
}

}  // namespace detail

/// LESO's parameters: the bandwidth and the discretisation.
template <std::floating_point T>
struct LesoParams {
  T omega0{T(50)};  ///< observer bandwidth: all three poles at -omega0 [rad/s], (0, inf)
  Discretization method{Discretization::kForwardEuler};  ///< how advance() steps over a sample
  /// The first field outside its domain, or no error.
  [[nodiscard]] ParamError validate() const noexcept { return validate_fields(*this); }
};

/// The fields of LesoParams (names, units, allowed ranges) for the readers and writers.
template <std::floating_point T>
struct Describe<LesoParams<T>>
    : Names<"leso", "LESO", "full-order linear ESO from y alone, poles at -omega0"> {
  using P = LesoParams<T>;  ///< the described struct
  /// The fields, in the order validate() checks them.
  static constexpr auto kFields =
      std::tuple{number_field("omega0", &P::omega0, Domain::kPositive, "rad/s", "bandwidth", true),
                 method_field(&P::method)};
};

/// Full-order linear extended state observer (Gao's bandwidth parameterisation) that
/// needs only y = x1. Writing x1'' = f + b0 u with the total disturbance
/// f = g' + h + (b - b0) u, it estimates (x1, x1', f):
///
///   z1' = z2 + l1 (y - z1),  z2' = z3 + b0 u + l2 (y - z1),  z3' = l3 (y - z1),
///   l1 = 3 w0, l2 = 3 w0^2, l3 = w0^3   (characteristic polynomial (s + w0)^3),
///
/// and returns e3_hat = -z3 and rate_estimate() = z2. Starts at z = (y(0), 0, 0).
/// For a slowly varying f the errors settle near x1' - z2 = 3 f'/w0^2, f - z3 = 3 f'/w0.
template <std::floating_point T>
class Leso : public detail::ObserverBase<T, LesoParams<T>, 3, true> {
  using Base = detail::ObserverBase<T, LesoParams<T>, 3, true>;
  using Base::p_;

 public:  // state: z1 ~ x1, z2 ~ x1', z3 ~ f
  using Base::Base;
  using typename Base::State;

  /// x1' estimate at the current sample; the controller forms e2 from it.
  [[nodiscard]] T rate_estimate() const noexcept { return z_[1]; }
  /// (x1' estimate), as LesoN<T, 2>::rate_estimates() (controller_n.hpp).
  [[nodiscard]] std::array<T, 1> rate_estimates() const noexcept { return {z_[1]}; }
  /// e3_hat = -z3; reads no signal.
  [[nodiscard]] T estimate(const ObserverSignals<T>&) const noexcept { return -z_[2]; }
  /// z(0) = (y(0), 0, 0).
  void start(const ObserverSignals<T>& sig) noexcept {
    z_[0] = sig.y;
    z_[1] = z_[2] = T(0);
    started_ = true;
  }
  /// false: z went non-finite or out of range; the observer restarts from the next sample's y
  /// (file comment).
  bool advance(const ObserverSignals<T>& sig, T u, T dt) noexcept {
    if (!started_) start(sig);
    if (p_.method == Discretization::kZeroOrderHold) {
      if (dt != zoh_dt_ || sig.b0 != zoh_b0_) build_zoh(dt, sig.b0);
      T next[3];
      for (int i = 0; i < 3; ++i)
        next[i] = phi_[i][0] * z_[0] + phi_[i][1] * z_[1] + phi_[i][2] * z_[2] + gamma_[i][0] * u +
                  gamma_[i][1] * sig.y;
      for (int i = 0; i < 3; ++i) z_[i] = next[i];
    } else {
      const State d = rates(sig, u);
      for (std::size_t i = 0; i < 3; ++i) z_[i] += dt * d[i];
    }
    if (detail::state_in_range(state())) return true;
    reset();
    return false;
  }
  /// (z1, z2, z3).
  [[nodiscard]] State state() const noexcept { return {z_[0], z_[1], z_[2]}; }
  /// z = x, started; x is not checked.
  void set_state(const State& x) noexcept {
    for (std::size_t i = 0; i < 3; ++i) z_[i] = x[i];
    started_ = true;
  }
  /// z' of the dynamics above at sig.y, sig.b0 and the applied u.
  [[nodiscard]] State rates(const ObserverSignals<T>& sig, T u) const noexcept {
    const T w = p_.omega0;
    const T innovation = sig.y - z_[0];
    return {z_[1] + T(3) * w * innovation, z_[2] + sig.b0 * u + T(3) * w * w * innovation,
            w * w * w * innovation};
  }
  /// 2 / omega0 for forward Euler, +inf for the zero-order hold.
  [[nodiscard]] T max_stable_step() const noexcept { return this->euler_limit(T(2) / p_.omega0); }
  /// z = 0, unstarted: the next advance() starts from its sample's y.
  void reset() noexcept {
    z_[0] = z_[1] = z_[2] = T(0);
    started_ = false;
  }
  [[nodiscard]] T z1() const noexcept { return z_[0]; }  ///< z1, the estimate of x1
  [[nodiscard]] T z2() const noexcept { return z_[1]; }  ///< z2, the estimate of x1'
  [[nodiscard]] T z3() const noexcept {
    return z_[2];
  }  ///< z3, the estimate of the total disturbance f

 private:
  // exp([[M, N], [0, 0]] dt) = [[Phi, Gamma], [0, I]] with z' = M z + N (u, y), in closed
  // form: M + w0 I is nilpotent (all poles at -w0), so exp(M dt) is exp(-h) times a
  // polynomial of h = w0 dt, and Gamma is its integral (derived in docs/maths.md). A generic
  // matrix exponential of this unbalanced matrix (entries from dt to w0^3 dt) was off by
  // 7e-11 relative at w0 dt = 5 and had no correct digit in the exp(-50)-sized entries at
  // w0 dt = 50.
  void build_zoh(T dt, T b0) noexcept {
    const T w = p_.omega0, h = w * dt, d = std::exp(-h);
    phi_[0][0] = d * (T(1) - T(2) * h + h * h / T(2));
    phi_[0][1] = d * dt * (T(1) - h / T(2));
    phi_[0][2] = d * dt * dt / T(2);
    phi_[1][0] = -d * w * h * (T(3) - h);
    phi_[1][1] = d * (T(1) + h - h * h);
    phi_[1][2] = d * dt * (T(1) + h);
    phi_[2][0] = -d * w * w * h * (T(1) - h / T(2));
    phi_[2][1] = -d * w * h * h / T(2);
    phi_[2][2] = d * (T(1) + h + h * h / T(2));
    // u enters z2 with b0: b0 int_0^dt exp(M t) dt e2.
    gamma_[0][0] = b0 * phi_[0][2];
    gamma_[1][0] = b0 * phi_[1][2];
    gamma_[2][0] = -b0 * h * h * h * detail::leso_g2(h);
    // y enters through L = -M e1: Gamma_y = (I - Phi) e1, 1 - Phi00 written as two terms
    // of one sign for h < 4 (and a small second one beyond).
    gamma_[0][1] = -std::expm1(-h) + d * h * (T(2) - h / T(2));
    gamma_[1][1] = -phi_[1][0];
    gamma_[2][1] = -phi_[2][0];
    zoh_dt_ = dt;
    zoh_b0_ = b0;
  }

  T z_[3] = {};
  bool started_ = false;
  T phi_[3][3] = {};
  T gamma_[3][2] = {};
  T zoh_dt_ = std::numeric_limits<T>::quiet_NaN();
  T zoh_b0_ = std::numeric_limits<T>::quiet_NaN();
};

}  // namespace adrcsm
