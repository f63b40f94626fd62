// adrcsm: what every observer is made of: the signals of a sample, the discretisation
// choice, and the base that holds an observer's parameters (observers.hpp has the observers).
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <utility>

#include "describe.hpp"
#include "params.hpp"

namespace adrcsm {

/// The largest magnitude an observer's state may reach: 2^(max_exponent / 2), about
/// sqrt(max) (1.3e154 in double, 1.8e19 in float), far beyond any physical signal. A state
/// past it comes from an extreme sample (an applied u = DBL_MAX steps LESO's z2 to
/// dt * DBL_MAX), and there the observer no longer works even while finite: a gain times
/// the state may overflow, and an increment of physical size is lost in the state's
/// rounding (a LESO left at z3 = -2.5e306, with the command u = 2.5e306 cancelling it in
/// z2', steps by exactly 0 and keeps the command there for ever, with no fault). advance()
/// treats such a state as a non-finite one (observers.hpp).
template <std::floating_point T>
constexpr T observer_state_limit() noexcept {
  T x = T(1);
  for (int i = 0; i < std::numeric_limits<T>::max_exponent / 2; ++i) x *= T(2);
  return x;
}

namespace detail {
/// Whether every entry of x is finite and within +-observer_state_limit() (false for NaN).
template <std::floating_point T, std::size_t N>
constexpr bool state_in_range(const std::array<T, N>& x) noexcept {
  constexpr T limit = observer_state_limit<T>();
  for (const T v : x)
    if (!(v <= limit && v >= -limit)) return false;
  return true;
}
}  // namespace detail

/// The signals of one sample that an observer may read.
template <std::floating_point T>
struct ObserverSignals {
  T y{};        ///< measured output x1
  T e2{};       ///< xd' - x1' (x1' measured, or estimated by a rate-estimating observer)
  T xd_ddot{};  ///< reference acceleration xd''
  T b0{T(1)};   ///< the controller's nominal input gain
  T e3_model{std::numeric_limits<T>::quiet_NaN()};  ///< e3 from a known model, if any
};

/// How an observer's continuous dynamics are stepped over one sample period.
enum class Discretization {
  kForwardEuler,   ///< x += dt * f(x, inputs at k)
  kZeroOrderHold,  ///< exact solution with inputs held over the period (linear observers)
};

/// The method field every stepped observer has.
template <class P>
constexpr auto method_field(Discretization P::*member) noexcept {
  return choice_field(
      "method", member,
      {{"euler", Discretization::kForwardEuler}, {"zoh", Discretization::kZeroOrderHold}},
      "discretisation over a sample: forward Euler, or exact zero-order hold");
}

// ---------------------------------------------------------------------------------------
namespace detail {

/// What every observer declares: its scalar, its parameters (validated on construction),
/// its key and its state vector of N entries. Observers derive from it and add estimate(),
/// start(), advance(), max_stable_step(), reset(), state(), set_state() and rates().
template <std::floating_point T, class P, int N, bool EstimatesRate = false>
class ObserverBase {
 public:
  using Scalar = T;
  using Params = P;
  static constexpr const char* kName = Describe<P>::kKey;
  static constexpr bool kEstimatesRate = EstimatesRate;
  /// Whether estimate() reads ObserverSignals::e3_model, the plant model's e3 (then the
  /// plant must know it: the simulator computes it for such an observer only).
  static constexpr bool kReadsModelE3 = false;
  static constexpr int kStates = N;
  using State = std::array<T, N>;

  explicit ObserverBase(const P& p = {}) : p_(p) { enforce(p_.validate()); }
  [[nodiscard]] const P& params() const noexcept { return p_; }

 protected:
  /// The forward-Euler step's stability limit, or +inf for the exact zero-order hold.
  [[nodiscard]] T euler_limit(T limit) const noexcept {
    return p_.method == Discretization::kZeroOrderHold ? std::numeric_limits<T>::infinity() : limit;
  }
  P p_;
};

/// An observer without state: every step is trivially stable and changes nothing.
template <std::floating_point T, class P>
class StatelessObserver : public ObserverBase<T, P, 0> {
 public:
  using ObserverBase<T, P, 0>::ObserverBase;
  using State = std::array<T, 0>;
  void start(const ObserverSignals<T>&) noexcept {}
  bool advance(const ObserverSignals<T>&, T, T) noexcept { return true; }
  [[nodiscard]] T max_stable_step() const noexcept { return std::numeric_limits<T>::infinity(); }
  void reset() noexcept {}
  [[nodiscard]] State state() const noexcept { return {}; }
  void set_state(const State&) noexcept {}
  [[nodiscard]] State rates(const ObserverSignals<T>&, T) const noexcept { return {}; }
};

}  // namespace detail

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

}  // namespace adrcsm
