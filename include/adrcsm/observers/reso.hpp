// adrcsm: RESO, the reduced-order extended state observer of the lumped disturbance, its parameters
// and their descriptor (observers.hpp has what every observer does).
#pragma once

#include <cmath>
#include <concepts>

#include "../observer_base.hpp"

namespace adrcsm {

/// RESO's parameters: the bandwidth, the initial estimate and the discretisation.
template <std::floating_point T>
struct ResoParams {
  T omega0{T(10)};  ///< observer bandwidth, the pole is at -omega0 [rad/s], (0, inf)
  T e3_hat0{T(0)};  ///< initial estimate e3_hat(0), finite
  Discretization method{Discretization::kForwardEuler};  ///< how advance() steps over a sample
  /// The first field outside its domain, or no error.
  [[nodiscard]] ParamError validate() const noexcept { return validate_fields(*this); }
};

/// The fields of ResoParams (names, units, allowed ranges) for the readers and writers.
template <std::floating_point T>
struct Describe<ResoParams<T>>
    : Names<"reso", "RESO", "reduced-order ESO: e3_hat' = omega0 (e3 - e3_hat)"> {
  using P = ResoParams<T>;  ///< the described struct
  /// The fields, in the order validate() checks them.
  static constexpr auto kFields = std::tuple{
      number_field("omega0", &P::omega0, Domain::kPositive, "rad/s", "bandwidth", true),
      number_field("e3_hat0", &P::e3_hat0, Domain::kFinite, "unit of e3", "initial estimate"),
      method_field(&P::method)};
};

/// Reduced-order extended state observer (paper eqs. 30-31), in the implementable
/// z-form that needs no e2':
///
///   z'     = -w0 z - w0^2 e2 + w0 (b0 u - xd'')
///   e3_hat = z + w0 e2,            z(0) = e3_hat0 - w0 e2(0)
///
/// Ideal form e3_hat' = w0 (e3 - e3_hat): the error e_d = e3 - e3_hat obeys
/// e_d' = e3' - w0 e_d, so |e_d(t)| <= |e_d(0)| exp(-w0 t) + sup|e3'| / w0.
template <std::floating_point T>
class Reso : public detail::ObserverBase<T, ResoParams<T>, 1> {
  using Base = detail::ObserverBase<T, ResoParams<T>, 1>;
  using Base::p_;

 public:
  using Base::Base;
  using typename Base::State;

  /// e3_hat = z + w0 e2; e3_hat0 until started (the first advance()).
  [[nodiscard]] T estimate(const ObserverSignals<T>& sig) const noexcept {
    return started_ ? z_ + p_.omega0 * sig.e2 : p_.e3_hat0;
  }
  /// z(0) = e3_hat0 - w0 e2(0), so that the first estimate is e3_hat0.
  void start(const ObserverSignals<T>& sig) noexcept {
    z_ = p_.e3_hat0 - p_.omega0 * sig.e2;
    started_ = true;
  }
  /// false: z went non-finite or out of range; the observer restarts from the next sample
  /// (file comment).
  bool advance(const ObserverSignals<T>& sig, T u, T dt) noexcept {
    if (!started_) start(sig);
    if (p_.method == Discretization::kZeroOrderHold) {
      const T w = p_.omega0;
      const T decay = std::exp(-w * dt);
      z_ = decay * z_ + (T(1) - decay) / w * forcing(sig, u);
    } else {
      z_ += dt * rates(sig, u)[0];
    }
    if (detail::state_in_range(state())) return true;
    reset();
    return false;
  }
  /// 2 / omega0 for forward Euler, +inf for the zero-order hold.
  [[nodiscard]] T max_stable_step() const noexcept { return this->euler_limit(T(2) / p_.omega0); }
  /// z = 0, unstarted: the next estimate() is e3_hat0 again.
  void reset() noexcept {
    z_ = T(0);
    started_ = false;
  }
  [[nodiscard]] T z() const noexcept { return z_; }  ///< the state z = e3_hat - w0 e2
  /// (z).
  [[nodiscard]] State state() const noexcept { return {z_}; }
  /// z = x[0], started; x is not checked.
  void set_state(const State& x) noexcept {
    z_ = x[0];
    started_ = true;
  }
  /// z' = -w0 z - w0^2 e2 + w0 (b0 u - xd'').
  [[nodiscard]] State rates(const ObserverSignals<T>& sig, T u) const noexcept {
    return {-p_.omega0 * z_ + forcing(sig, u)};
  }

 private:
  [[nodiscard]] T forcing(const ObserverSignals<T>& sig, T u) const noexcept {
    const T w = p_.omega0;
    return -w * w * sig.e2 + w * (sig.b0 * u - sig.xd_ddot);
  }

  T z_{};
  bool started_ = false;
};

}  // namespace adrcsm
