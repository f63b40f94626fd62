// adrcsm: observers of the lumped disturbance e3.
//
// Error dynamics (docs/maths.md): e1' = e2, e2' = xd'' + e3 - b0*u, e3 = -(g' + h), where
// g is the unmatched and h the matched uncertainty of x1' = x2 + g, x2' = h + b*u.
// An observer turns the signals of one sample into e3_hat and is then stepped over the
// sample period with the input that was really applied (after saturation):
//
//   T e3_hat = obs.estimate(sig);      // sample k, may read sig.e2 of sample k; const
//   obs.advance(sig, u_applied, dt_s); // state from k to k+1
//
// An observer whose initial state depends on the first sample (RESO, LESO) takes it in
// start(sig), which the first advance() calls; until then estimate() answers what the
// started observer would. A sample that is never advanced leaves no trace.
//
// Observers whose class sets kEstimatesRate also estimate x1' from y alone
// (rate_estimate()); the controller then forms e2 from that estimate.
//
// For continuous-time simulation every observer also exposes its state vector
// (kStates entries, state() / set_state()) and its continuous dynamics rates(sig, u);
// forward-Euler advance() is state += dt * rates.
//
// max_stable_step() is the largest sample period dt for which advance() is stable (its
// error dynamics decay): +inf for the exact zero-order-hold steps and for the stateless
// observers; for forward Euler, whose step multiplies the error by 1 - dt * pole,
// 2 / omega0 for RESO and LESO (every pole at -omega0) and 2 k for USDE (pole -1/k).
// The simulator warns when a scenario's sample time reaches it (docs/simulation.md).
//
// A state that stays sane: advance() returns false when the step left a state that is not
// finite or lies beyond +-observer_state_limit() (observer_base.hpp): a finite but extreme
// sample, e.g. xd'' = 1.7e308 into RESO or y = DBL_MAX into LESO, overflows, and an
// applied u = DBL_MAX steps LESO's z2 to 1.8e305. The observer has then reset itself to its
// unstarted state, as reset() does, so that the next sample's estimate() is the started
// observer's and the next advance() starts it again from that sample's measurement
// (start()); the controller reports it as kFaultObserverRestart (the controller also
// restarts an observer whose state alone makes a sample's estimate or command non-finite:
// controller.hpp). set_state() takes what it is given: a simulator that integrates rates()
// checks the states itself.
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <utility>

#include "describe.hpp"
#include "observer_base.hpp"
#include "params.hpp"

namespace adrcsm {

// ---------------------------------------------------------------------------------------
/// The no-observer's parameters: none.
struct NoObserverParams {
  ParamError validate() const noexcept { return {}; }
};
template <>
struct Describe<NoObserverParams> {
  static constexpr const char* kKey = "none";
  static constexpr const char* kOwner = "no observer";
  static constexpr const char* kDoc = "no observer: e3_hat = 0";
  static constexpr std::tuple<> kFields{};
};

/// The model observer's parameters: none.
struct ModelObserverParams {
  ParamError validate() const noexcept { return {}; }
};
template <>
struct Describe<ModelObserverParams> {
  static constexpr const char* kKey = "model";
  static constexpr const char* kOwner = "model observer";
  static constexpr const char* kDoc = "e3_hat = the plant's true e3 (needs a plant that knows it)";
  static constexpr std::tuple<> kFields{};
};

/// No observer: e3_hat = 0 (the paper's plain "BRL" curves of Figs 7-10).
template <std::floating_point T>
class NoObserver : public detail::StatelessObserver<T, NoObserverParams> {
 public:
  using detail::StatelessObserver<T, NoObserverParams>::StatelessObserver;
  T estimate(const ObserverSignals<T>&) const noexcept { return T(0); }
};

/// Model-supplied disturbance: e3_hat = sig.e3_model, the -(g' + h) that the caller
/// computes from a known plant. Used to compare reaching laws with the observer removed.
template <std::floating_point T>
class ModelObserver : public detail::StatelessObserver<T, ModelObserverParams> {
 public:
  using detail::StatelessObserver<T, ModelObserverParams>::StatelessObserver;
  static constexpr bool kReadsModelE3 = true;
  T estimate(const ObserverSignals<T>& sig) const noexcept { return sig.e3_model; }
};

// ---------------------------------------------------------------------------------------
template <std::floating_point T>
struct ResoParams {
  T omega0{T(10)};  ///< observer bandwidth, the pole is at -omega0 [rad/s], (0, inf)
  T e3_hat0{T(0)};  ///< initial estimate e3_hat(0), finite
  Discretization method{Discretization::kForwardEuler};
  ParamError validate() const noexcept { return validate_fields(*this); }
};

template <std::floating_point T>
struct Describe<ResoParams<T>> {
  using P = ResoParams<T>;
  static constexpr const char* kKey = "reso";
  static constexpr const char* kOwner = "RESO";
  static constexpr const char* kDoc = "reduced-order ESO: e3_hat' = omega0 (e3 - e3_hat)";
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

  T estimate(const ObserverSignals<T>& sig) const noexcept {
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
  T max_stable_step() const noexcept { return this->euler_limit(T(2) / p_.omega0); }
  void reset() noexcept {
    z_ = T(0);
    started_ = false;
  }
  T z() const noexcept { return z_; }
  State state() const noexcept { return {z_}; }
  void set_state(const State& x) noexcept {
    z_ = x[0];
    started_ = true;
  }
  State rates(const ObserverSignals<T>& sig, T u) const noexcept {
    return {-p_.omega0 * z_ + forcing(sig, u)};
  }

 private:
  T forcing(const ObserverSignals<T>& sig, T u) const noexcept {
    const T w = p_.omega0;
    return -w * w * sig.e2 + w * (sig.b0 * u - sig.xd_ddot);
  }

  T z_{};
  bool started_ = false;
};

// ---------------------------------------------------------------------------------------
template <std::floating_point T>
struct UsdeParams {
  T k{T(0.1)};  ///< filter time constant [s], (0, inf); the paper's "k = 10" is read
                ///< as a bandwidth of 10 rad/s, k = 0.1 s (docs/maths.md, section 5)
  Discretization method{Discretization::kForwardEuler};
  ParamError validate() const noexcept { return validate_fields(*this); }
};

template <std::floating_point T>
struct Describe<UsdeParams<T>> {
  using P = UsdeParams<T>;
  static constexpr const char* kKey = "usde";
  static constexpr const char* kOwner = "USDE";
  static constexpr const char* kDoc = "unknown-system-dynamics estimator, filters k v_f' + v_f = v";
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

  T estimate(const ObserverSignals<T>& sig) const noexcept {
    return (sig.e2 - e2_f_) / p_.k - xdd_f_ + sig.b0 * u_f_;
  }
  void start(const ObserverSignals<T>&) noexcept {}  // the filters start at zero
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
  T max_stable_step() const noexcept { return this->euler_limit(T(2) * p_.k); }
  void reset() noexcept { e2_f_ = xdd_f_ = u_f_ = T(0); }
  State state() const noexcept { return {e2_f_, xdd_f_, u_f_}; }
  void set_state(const State& x) noexcept {
    e2_f_ = x[0];
    xdd_f_ = x[1];
    u_f_ = x[2];
  }
  State rates(const ObserverSignals<T>& sig, T u) const noexcept {
    return {(sig.e2 - e2_f_) / p_.k, (sig.xd_ddot - xdd_f_) / p_.k, (u - u_f_) / p_.k};
  }

  T e2_filtered() const noexcept { return e2_f_; }
  T xd_ddot_filtered() const noexcept { return xdd_f_; }
  T u_filtered() const noexcept { return u_f_; }

 private:
  T e2_f_{}, xdd_f_{}, u_f_{};
};

// ---------------------------------------------------------------------------------------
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

template <std::floating_point T>
struct LesoParams {
  T omega0{T(50)};  ///< observer bandwidth: all three poles at -omega0 [rad/s], (0, inf)
  Discretization method{Discretization::kForwardEuler};
  ParamError validate() const noexcept { return validate_fields(*this); }
};

template <std::floating_point T>
struct Describe<LesoParams<T>> {
  using P = LesoParams<T>;
  static constexpr const char* kKey = "leso";
  static constexpr const char* kOwner = "LESO";
  static constexpr const char* kDoc = "full-order linear ESO from y alone, poles at -omega0";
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
  T rate_estimate() const noexcept { return z_[1]; }
  T estimate(const ObserverSignals<T>&) const noexcept { return -z_[2]; }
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
  State state() const noexcept { return {z_[0], z_[1], z_[2]}; }
  void set_state(const State& x) noexcept {
    for (std::size_t i = 0; i < 3; ++i) z_[i] = x[i];
    started_ = true;
  }
  State rates(const ObserverSignals<T>& sig, T u) const noexcept {
    const T w = p_.omega0;
    const T innovation = sig.y - z_[0];
    return {z_[1] + T(3) * w * innovation, z_[2] + sig.b0 * u + T(3) * w * w * innovation,
            w * w * w * innovation};
  }
  T max_stable_step() const noexcept { return this->euler_limit(T(2) / p_.omega0); }
  void reset() noexcept {
    z_[0] = z_[1] = z_[2] = T(0);
    started_ = false;
  }
  T z1() const noexcept { return z_[0]; }
  T z2() const noexcept { return z_[1]; }
  T z3() const noexcept { return z_[2]; }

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

// ---------------------------------------------------------------------------------------
/// What the controller needs of an observer.
template <class O>
concept Observer = std::floating_point<typename O::Scalar> &&
    requires(O& obs, const ObserverSignals<typename O::Scalar>& sig, typename O::Scalar v) {
  { std::as_const(obs).estimate(sig) } -> std::same_as<typename O::Scalar>;
  obs.start(sig);
  { obs.advance(sig, v, v) } -> std::same_as<bool>;  // false: state out of range, restarted
  { std::as_const(obs).max_stable_step() } -> std::same_as<typename O::Scalar>;
  obs.reset();
  { O::kName } -> std::convertible_to<const char*>;
  { O::kEstimatesRate } -> std::convertible_to<bool>;
  { O::kReadsModelE3 } -> std::convertible_to<bool>;
  { O::kStates } -> std::convertible_to<int>;
  { obs.state() } -> std::same_as<typename O::State>;
  obs.set_state(obs.state());
  { obs.rates(sig, v) } -> std::same_as<typename O::State>;
  typename O::Params;
} && Described<typename O::Params> && std::constructible_from<O, typename O::Params>;

/// Every observer, in the order scenario files, the command and the docs list them.
template <std::floating_point T>
using AllObservers = TypeList<NoObserver<T>, ModelObserver<T>, Reso<T>, Usde<T>, Leso<T>>;

namespace detail {
// Constrained on the concept, so that a type that does not satisfy it is named in the
// compiler's message with the requirement it misses.
template <Observer O>
constexpr bool valid_observer() noexcept {
  return true;
}
template <class... O>
constexpr bool valid_observers(TypeList<O...>) noexcept {
  return (valid_observer<O>() && ...) && keys_unique<typename O::Params...>();
}
static_assert(valid_observers(AllObservers<double>{}) && valid_observers(AllObservers<float>{}),
              "two observers in AllObservers share a key (Describe<Params>::kKey)");
}  // namespace detail

}  // namespace adrcsm
