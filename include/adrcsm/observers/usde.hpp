// adrcsm: USDE, the uncertainty and disturbance estimator the paper compares against, its
// parameters and their descriptor (observers.hpp has what every observer does).
#pragma once

#include <cmath>
#include <concepts>

#include "../observer_base.hpp"

namespace adrcsm {

/// USDE's parameters: the filter time constant and the discretisation.
template <std::floating_point T>
struct UsdeParams {
  T k{T(0.1)};  ///< filter time constant [s], (0, inf); the paper's "k = 10" is read
                ///< as a bandwidth of 10 rad/s, k = 0.1 s (docs/maths.md, section 5)
  Discretization method{Discretization::kForwardEuler};  ///< how advance() steps over a sample
  /// The first field outside its domain, or no error.
  [[nodiscard]] ParamError validate() const noexcept { return validate_fields(*this); }
};

/// The fields of UsdeParams (names, units, allowed ranges) for the readers and writers.
template <std::floating_point T>
struct Describe<UsdeParams<T>>
    : Names<"usde", "USDE", "unknown-system-dynamics estimator, filters k v_f' + v_f = v"> {
  using P = UsdeParams<T>;  ///< the described struct
  /// The fields, in the order validate() checks them.
  static constexpr auto kFields =
      std::tuple{number_field("k", &P::k, Domain::kPositive, "s", "filter time constant", true),
                 method_field(&P::method)};
};

/// Unknown-system-dynamics estimator (Na et al., IEEE TIE 67(5), 2020), the paper's
/// comparison observer. Three first-order low-pass filters k v_f' + v_f = v, v in
/// {e2, xd'', u}, from zero, and
///
///   e3_hat = (e2 - e2_f) / k - xd''_f + b0 u_f,
///
/// the filtered e3 (e2' = xd'' + e3 - b0 u through 1/(k s + 1)); its error obeys
/// k err' + err = k e3'.
template <std::floating_point T>
class Usde : public detail::ObserverBase<T, UsdeParams<T>, 3> {
  using Base = detail::ObserverBase<T, UsdeParams<T>, 3>;
  using Base::p_;

 public:  // state: e2_f, xd''_f, u_f
  using Base::Base;
  using typename Base::State;

  /// e3_hat = (e2 - e2_f) / k - xd''_f + b0 u_f.
  [[nodiscard]] T estimate(const ObserverSignals<T>& sig) const noexcept {
    return (sig.e2 - e2_f_) / p_.k - xdd_f_ + sig.b0 * u_f_;
  }
  void start(const ObserverSignals<T>&) noexcept {}  ///< nothing: the filters start at zero
  /// false: a filter went non-finite or out of range; all restart from zero (file comment).
  bool advance(const ObserverSignals<T>& sig, T u, T dt) noexcept {
    // Every filter has the same pole; its step fraction is shared.
    const T gain =
        p_.method == Discretization::kZeroOrderHold ? -std::expm1(-dt / p_.k) : dt / p_.k;
    e2_f_ += gain * (sig.e2 - e2_f_);
    xdd_f_ += gain * (sig.xd_ddot - xdd_f_);
    u_f_ += gain * (u - u_f_);
    if (detail::state_in_range(state())) return true;
    reset();
    return false;
  }
  /// 2 k for forward Euler, +inf for the zero-order hold.
  [[nodiscard]] T max_stable_step() const noexcept { return this->euler_limit(T(2) * p_.k); }
  /// Every filter back to zero.
  void reset() noexcept { e2_f_ = xdd_f_ = u_f_ = T(0); }
  /// (e2_f, xd''_f, u_f).
  [[nodiscard]] State state() const noexcept { return {e2_f_, xdd_f_, u_f_}; }
  /// The filters = x; x is not checked.
  void set_state(const State& x) noexcept {
    e2_f_ = x[0];
    xdd_f_ = x[1];
    u_f_ = x[2];
  }
  /// The filters' rates (v - v_f) / k for v = e2, xd'', u.
  [[nodiscard]] State rates(const ObserverSignals<T>& sig, T u) const noexcept {
    return {(sig.e2 - e2_f_) / p_.k, (sig.xd_ddot - xdd_f_) / p_.k, (u - u_f_) / p_.k};
  }

  [[nodiscard]] T e2_filtered() const noexcept { return e2_f_; }  ///< e2_f, e2 through 1/(k s + 1)
  [[nodiscard]] T xd_ddot_filtered() const noexcept {
    return xdd_f_;
  }  ///< xd''_f, xd'' through 1/(k s + 1)
  [[nodiscard]] T u_filtered() const noexcept { return u_f_; }  ///< u_f, u through 1/(k s + 1)

 private:
  T e2_f_{}, xdd_f_{}, u_f_{};
};

}  // namespace adrcsm
