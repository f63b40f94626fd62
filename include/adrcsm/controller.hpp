// adrcsm: the modified ADRC-SM controller (Zhang et al. 2022, section 3).
//
// For the plant x1' = x2 + g, x2' = h + b u, with e1 = xd - x1, e2 = xd' - x1',
// s = c1 e1 + e2 and e3 = -(g' + h):  s' = c1 e2 + xd'' + e3 - b u.
// Asking for s' = law(s) (= -eps K(s)) gives the command
//
//   u = (c1 e2 + xd'' + e3_hat - law(s)) / b0,    saturated to |u| <= u_max,
//
// and with b0 = b the loop is s' = law(s) + (e3 - e3_hat).
//
//   adrcsm::SlidingModeController ctl({.c1 = 10, .b0 = 1},
//                                     adrcsm::Brl<double>({.epsilon = 30, .a = 0.5}),
//                                     adrcsm::Reso<double>({.omega0 = 10}));
//   for (;;) {                                   // every T seconds
//     double u = ctl.update({xd, xd_dot, xd_ddot}, {y, y_dot}, T);
//     if (ctl.faults()) { /* a bad sample was held over, or the observer restarted */ }
//     apply(u);
//   }
//
// update() allocates nothing and throws nothing. Wrap the law in SampledSafe (sampled.hpp)
// to keep one sample from carrying s across the surface (in the loop's nominal model).
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <utility>

#include "observers.hpp"
#include "params.hpp"
#include "reaching_laws.hpp"
#include "sampled.hpp"
#include "surface.hpp"

namespace adrcsm {

/// The controller's parameters: the surface's slope, the nominal input gain, the saturation.
template <std::floating_point T>
struct ControllerParams {
  T c1{T(10)};  ///< sliding-surface slope [1/s], (0, inf)
  T b0{T(1)};   ///< nominal input gain [x1'' units per u unit], finite and nonzero
  T u_max{std::numeric_limits<T>::infinity()};  ///< saturation |u| <= u_max, (0, inf]
  /// The first field outside its domain, or no error.
  [[nodiscard]] ParamError validate() const noexcept { return validate_fields(*this); }
};

/// The fields of ControllerParams (names, units, allowed ranges) for the readers and writers.
template <std::floating_point T>
struct Describe<ControllerParams<T>>
    : Names<"", "controller", "u = sat((c1 e2 + xd'' + e3_hat + eps K(s)) / b0)"> {
  using P = ControllerParams<T>;  ///< the described struct
  /// The fields, in the order validate() checks them.
  static constexpr auto kFields = std::tuple{
      number_field("c1", &P::c1, Domain::kPositive, "1/s", "sliding-surface slope", true),
      number_field("b0", &P::b0, Domain::kNonZero, "x1'' per unit of u", "nominal input gain"),
      number_field("u_max", &P::u_max, Domain::kPositiveOrInf, "unit of u",
                   "saturation |u| <= u_max")};
};

/// The reference and its first two derivatives at one sample.
template <std::floating_point T>
struct Reference {
  T xd{};       ///< the reference xd
  T xd_dot{};   ///< its first derivative xd'
  T xd_ddot{};  ///< its second derivative xd''
};

/// One sample's measurement. y_dot = x1' = x2 + g is ignored by rate-estimating
/// observers (LESO); e3_model is read only by the "model" observer.
template <std::floating_point T>
struct Measurement {
  T y{};                                            ///< measured output x1
  T y_dot{std::numeric_limits<T>::quiet_NaN()};     ///< measured x1' = x2 + g
  T e3_model{std::numeric_limits<T>::quiet_NaN()};  ///< e3 of a known model
};

/// Fault bits, sticky until clear_faults() or reset().
enum Fault : unsigned {
  kFaultNone = 0,               ///< no fault
  kFaultMeasurement = 1u << 0,  ///< y or y_dot not finite: last command held
  kFaultReference = 1u << 1,    ///< xd, xd' or xd'' not finite: last command held
  kFaultSampleTime = 1u << 2,   ///< dt < 0 or not finite: last command held
  /// e3_hat or the command not finite, even with the observer restarted: last command held
  kFaultEstimate = 1u << 3,
  /// The observer restarted, as on its first sample, for one of two reasons. Its step left a
  /// state not finite or out of range (observer_state_limit()) after a finite but extreme
  /// sample (e.g. xd'' = 1.7e308): that sample's command was applied, and the observer
  /// restarts from the next good sample's measurement. Or a sample's estimate or command
  /// was not finite and the restarted observer's command is (whether the state or the
  /// sample's extreme value, through the observer's gains, made it so): the observer
  /// restarts from that sample, whose command is the restarted observer's.
  kFaultObserverRestart = 1u << 4,
};

/// What the controller computed at its last good sample.
template <std::floating_point T>
struct ControllerState {
  /// \var e1
  /// e1 = xd - x1.
  /// \var e2
  /// e2 = xd' - x1', with x1' measured or estimated by the observer.
  /// \var s
  /// s = c1 e1 + e2.
  /// \var e3_hat
  /// The observer's estimate of e3.
  T e1{}, e2{}, s{}, e3_hat{};
  T u_unsaturated{};  ///< before saturation
  T u{};              ///< the command applied
};

namespace detail {

/// What SlidingModeController and SlidingModeControllerN share: the parameters (validated on
/// construction), the law, the observer, the last good sample's state and the fault bits,
/// their accessors, and the sample step of update() around the derived class's evaluation.
template <class Law, class Obs, class P, class S>
class ControllerBase {
 public:
  using Scalar = typename Law::Scalar;  ///< the law's and the observer's float or double
  using Params = P;                     ///< the controller's parameters

  /// The controller with parameters p, the law and the observer; enforce()s p.validate().
  ControllerBase(const P& p, const Law& law, const Obs& obs) : p_(p), law_(law), obs_(obs) {
    enforce(p_.validate());
  }

  /// Every state back to its initial value; faults cleared.
  void reset() noexcept {
    obs_.reset();
    state_ = {};
    faults_ = kFaultNone;
  }

  /// The Fault bits set since construction or the last clear_faults() or reset().
  [[nodiscard]] unsigned faults() const noexcept { return faults_; }
  /// Clears the fault bits; every state stays as it is.
  void clear_faults() noexcept { faults_ = kFaultNone; }
  /// What the controller computed at its last good sample.
  const S& state() const noexcept { return state_; }
  /// The controller's parameters.
  [[nodiscard]] const P& params() const noexcept { return p_; }
  /// The reaching law.
  const Law& law() const noexcept { return law_; }
  /// The observer.
  const Obs& observer() const noexcept { return obs_; }
  /// The observer, for a continuous-time simulation to set its state.
  Obs& observer() noexcept { return obs_; }

 protected:
  /// One sample, as the derived update() documents, for `evaluate(observer)` returning an
  /// Evaluation (signals, state with the command u, fault).
  template <class Evaluate>
  Scalar update_sample(Scalar dt_s, Evaluate&& evaluate) noexcept {
    using T = Scalar;
    auto hold = [&](unsigned f) {
      faults_ |= f;
      return state_.u;
    };
    if (!(dt_s >= T(0)) || !std::isfinite(dt_s)) return hold(kFaultSampleTime);
    if (dt_s == T(0)) return state_.u;
    auto ev = evaluate(std::as_const(obs_));
    if constexpr (Obs::kStates > 0) {
      if (ev.fault == kFaultEstimate) {
        Obs restarted = obs_;
        restarted.reset();
        const auto again = evaluate(std::as_const(restarted));
        if (again.fault == kFaultNone) {
          obs_ = restarted;
          faults_ |= kFaultObserverRestart;
          ev = again;
        }
      }
    }
    if (ev.fault != kFaultNone) return hold(ev.fault);
    if (!obs_.advance(ev.signals, ev.state.u, dt_s)) faults_ |= kFaultObserverRestart;
    state_ = ev.state;
    return state_.u;
  }

  P p_;                           ///< the parameters
  Law law_;                       ///< the reaching law
  Obs obs_;                       ///< the observer
  S state_{};                     ///< the last good sample's quantities
  unsigned faults_ = kFaultNone;  ///< the sticky Fault bits
};

}  // namespace detail

/// The modified ADRC-SM controller of a reaching law and an observer of one scalar type. For
/// the plant x1' = x2 + g, x2' = h + b u, with \f$e_1 = x_d - x_1\f$, \f$e_2 = \dot x_d - \dot
/// x_1\f$, \f$s = c_1 e_1 + e_2\f$ and \f$e_3 = -(\dot g + h)\f$, asking for \f$\dot s =
/// \mathrm{law}(s)\f$ gives \f[ u = \frac{c_1 e_2 + \ddot x_d + \hat e_3 - \mathrm{law}(s)}{b_0},
///     \qquad |u| \le u_{max}, \f]
/// and with b0 = b the loop is \f$\dot s = \mathrm{law}(s) + (e_3 - \hat e_3)\f$. update() runs
/// one sample; evaluate() computes a command.
template <ReachingLaw Law, Observer Obs>
requires std::same_as<typename Law::Scalar, typename Obs::Scalar>
class SlidingModeController
    : public detail::ControllerBase<Law, Obs, ControllerParams<typename Law::Scalar>,
                                    ControllerState<typename Law::Scalar>> {
  using Base = detail::ControllerBase<Law, Obs, ControllerParams<typename Law::Scalar>,
                                      ControllerState<typename Law::Scalar>>;
  using Base::p_;

 public:
  using typename Base::Params;
  using typename Base::Scalar;
  using T = Scalar;  ///< Scalar

  /// The controller with parameters p, the law and the observer; enforce()s p.validate().
  SlidingModeController(const Params& p, const Law& law, const Obs& obs) : Base(p, law, obs) {}

  /// What one evaluation of the law found: the observer's inputs, the controller's
  /// quantities and a fault bit (kFaultNone when the command is good).
  struct Evaluation {
    ObserverSignals<T> signals;   ///< what the observer reads (value-initialised on a fault)
    ControllerState<T> state;     ///< the controller's quantities (value-initialised on a fault)
    unsigned fault = kFaultNone;  ///< one Fault bit, kFaultNone when the command is good
  };

  /// The command for this instant, to be held for dt_s seconds (0: continuous time); changes
  /// nothing. Continuous-time simulation calls it with the observer state set by
  /// set_state(); sampled use goes through update(). dt_s matters only to a law with a
  /// sampled form (SampledSafe: the cap or the implicit step), which reads the one-step map
  /// of this controller's c1 and the sample's e2 (sampled.hpp).
  Evaluation evaluate(const Reference<T>& r, const Measurement<T>& m,
                      T dt_s = T(0)) const noexcept {
    return evaluate_with(this->obs_, r, m, dt_s);
  }

  /// One sample: compute the command from the reference and measurement of this
  /// instant, then step the observer over dt_s [s] (the period the command is held).
  /// dt_s == 0 returns the last command and leaves every state as it is. A bad input
  /// (see Fault) holds the last command, leaves the observer as it is and sets a fault.
  /// The observer restarts (kFaultObserverRestart) when its step leaves a state not finite
  /// or out of range, from the next sample; and when the sample's estimate or command is not
  /// finite but the restarted observer's is, from this sample, which then gets the
  /// restarted observer's command. So no state of the observer can hold the command for
  /// ever: only a sample whose command is not finite even with the observer restarted is
  /// held over (kFaultEstimate).
  T update(const Reference<T>& r, const Measurement<T>& m, T dt_s) noexcept {
    return this->update_sample(dt_s,
                               [&](const Obs& obs) { return evaluate_with(obs, r, m, dt_s); });
  }

 private:
  Evaluation evaluate_with(const Obs& obs, const Reference<T>& r, const Measurement<T>& m,
                           T dt_s) const noexcept {
    auto fault = [](unsigned f) {
      Evaluation ev{};
      ev.fault = f;
      return ev;
    };
    if (!std::isfinite(r.xd) || !std::isfinite(r.xd_dot) || !std::isfinite(r.xd_ddot))
      return fault(kFaultReference);
    if (!std::isfinite(m.y)) return fault(kFaultMeasurement);
    T y_dot = m.y_dot;
    if constexpr (Obs::kEstimatesRate) {
      y_dot = obs.rate_estimate();
    } else if (!std::isfinite(y_dot)) {
      return fault(kFaultMeasurement);
    }
    const ObserverSignals<T> sig{m.y, r.xd_dot - y_dot, r.xd_ddot, p_.b0, m.e3_model};
    const T e1 = r.xd - m.y;
    const T s = SlidingSurface<T>{p_.c1}(e1, sig.e2);
    const T e3_hat = obs.estimate(sig);
    const T v = held_rate(this->law_, s, HeldSample<T>{dt_s, p_.c1, sig.e2});
    const T u_raw = (p_.c1 * sig.e2 + r.xd_ddot + e3_hat - v) / p_.b0;
    if (!std::isfinite(e3_hat) || !std::isfinite(u_raw)) return fault(kFaultEstimate);
    return {
        sig, {e1, sig.e2, s, e3_hat, u_raw, std::clamp(u_raw, -p_.u_max, p_.u_max)}, kFaultNone};
  }
};

}  // namespace adrcsm
