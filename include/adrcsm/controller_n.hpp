// adrcsm: the ADRC-SM controller of a plant of order N (the output's relative degree).
//
// For y^(N) = f + b u, with the errors e^(k) = xd^(k) - y^(k) (k < N), the surface
// s = e^(N-1) + c_(N-2) e^(N-2) + ... + c_0 e (surface.hpp) and the lumped disturbance
// e3 = -f - (b - b0) u:  s' = sum_k c_k e^(k+1) + xd^(N) + e3 - b0 u. Asking for s' = law(s):
//
//   u = (sum_k c_k e^(k+1) + xd^(N) + e3_hat - law(s)) / b0,    saturated to |u| <= u_max,
//
// and the loop is s' = law(s) + (e3 - e3_hat). N = 2 is SlidingModeController's law with
// c_0 = c1 and the same arithmetic in the same order. The observers see the highest error
// derivative e^(N-1) as ObserverSignals::e2 and xd^(N) as xd_ddot: RESO, USDE, the model and
// none then estimate e3 at any order unchanged (e^(N-1)' = xd^(N) + e3 - b0 u, as
// e2' = xd'' + e3 - b0 u at N = 2); LesoN<T, N> also estimates y', ..., y^(N-1) from y.
//
//   adrcsm::SlidingModeControllerN<adrcsm::Brl<double>, adrcsm::LesoN<double, 3>, 3> ctl(
//       {.surface = adrcsm::SurfaceN<double, 3>::from_bandwidth(20), .b0 = 40},
//       adrcsm::Brl<double>({.epsilon = 30, .a = 0.5}), adrcsm::LesoN<double, 3>({.omega0 = 200}));
//   double u = ctl.update({{xd, xd_dot, xd_ddot, xd_dddot}}, {.y = y}, T);
//
// update() allocates nothing and throws nothing; faults as SlidingModeController's.
// A sampled-safe law (SampledSafe) reads the one-step map of N = 2 there and the Euler map,
// s[k+1] = s[k] + T v, at every other order.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>

#include "controller.hpp"
#include "surface.hpp"

namespace adrcsm {

/// The order-N controller's parameters: the surface, the nominal input gain, the saturation.
template <std::floating_point T, int N>
struct ControllerNParams {
  SurfaceN<T, N> surface = SurfaceN<T, N>::from_bandwidth(T(10));  ///< the sliding surface
  T b0{T(1)};  ///< nominal input gain [y^(N) units per u unit], finite and nonzero
  T u_max{std::numeric_limits<T>::infinity()};  ///< saturation |u| <= u_max, (0, inf]
  /// The surface's error (surface.hpp), else the first of b0 and u_max outside its domain.
  [[nodiscard]] ParamError validate() const noexcept {
    if (const ParamError e = surface.validate()) return e;
    if (!(b0 != T(0)) || !std::isfinite(b0))
      return {"controller", "b0", static_cast<double>(b0), "(-inf, 0) or (0, inf)"};
    if (!(u_max > T(0))) return {"controller", "u_max", static_cast<double>(u_max), "(0, inf]"};
    return {};
  }
};

/// The reference and its first N derivatives at one sample: xd, xd', ..., xd^(N).
template <std::floating_point T, int N>
struct ReferenceN {
  std::array<T, N + 1> derivatives{};  ///< derivatives[k] = xd^(k)
};

/// One sample's measurement: y and its measured derivatives y', ..., y^(N-1) (read unless the
/// observer estimates them, as LesoN does); e3_model is read only by the "model" observer.
template <std::floating_point T, int N>
struct MeasurementN {
  T y{};  ///< measured output
  /// rates[k - 1] = y^(k), k = 1 ... N-1
  std::array<T, N - 1> rates = filled(std::numeric_limits<T>::quiet_NaN());
  T e3_model{std::numeric_limits<T>::quiet_NaN()};  ///< e3 of a known model

  /// An array of N - 1 entries, each v.
  static constexpr std::array<T, N - 1> filled(T v) noexcept {
    std::array<T, N - 1> a{};
    for (T& x : a) x = v;
    return a;
  }
};

/// What the order-N controller computed at its last good sample.
template <std::floating_point T, int N>
struct ControllerNState {
  std::array<T, N> errors{};  ///< errors[k] = xd^(k) - y^(k), y^(k) measured or estimated
  T s{};                      ///< the surface
  T e3_hat{};                 ///< the observer's estimate of e3
  T u_unsaturated{};          ///< before saturation
  T u{};                      ///< the command applied
};

/// The ADRC-SM controller of order N (file comment); update() runs one sample, evaluate()
/// computes a command. Obs either reads measured rates or estimates them (kEstimatesRate:
/// then it has rate_estimates() of N - 1 entries, as LesoN<T, N> has).
template <ReachingLaw Law, Observer Obs, int N>
requires std::same_as<typename Law::Scalar, typename Obs::Scalar> && PlantOrder<N>
class SlidingModeControllerN
    : public detail::ControllerBase<Law, Obs, ControllerNParams<typename Law::Scalar, N>,
                                    ControllerNState<typename Law::Scalar, N>> {
  using Base = detail::ControllerBase<Law, Obs, ControllerNParams<typename Law::Scalar, N>,
                                      ControllerNState<typename Law::Scalar, N>>;
  using Base::p_;

 public:
  using typename Base::Params;
  using typename Base::Scalar;
  using T = Scalar;                 ///< Scalar
  static constexpr int kOrder = N;  ///< the plant order

  /// The controller with parameters p, the law and the observer; enforce()s p.validate().
  SlidingModeControllerN(const Params& p, const Law& law, const Obs& obs) : Base(p, law, obs) {}

  /// What one evaluation found: the observer's inputs, the controller's quantities and a
  /// fault bit (kFaultNone when the command is good).
  struct Evaluation {
    ObserverSignals<T> signals;    ///< what the observer reads (value-initialised on a fault)
    ControllerNState<T, N> state;  ///< the controller's quantities (value-initialised on a fault)
    unsigned fault = kFaultNone;   ///< one Fault bit, kFaultNone when the command is good
  };

  /// The command for this instant, to be held for dt_s seconds (0: continuous time); changes
  /// nothing (SlidingModeController::evaluate).
  Evaluation evaluate(const ReferenceN<T, N>& r, const MeasurementN<T, N>& m,
                      T dt_s = T(0)) const noexcept {
    return evaluate_with(this->obs_, r, m, dt_s);
  }

  /// One sample, as SlidingModeController::update: the command from this instant's reference
  /// and measurement, then the observer stepped over dt_s [s]; a bad input holds the last
  /// command and sets a fault; an observer whose state makes the command non-finite restarts.
  T update(const ReferenceN<T, N>& r, const MeasurementN<T, N>& m, T dt_s) noexcept {
    return this->update_sample(dt_s,
                               [&](const Obs& obs) { return evaluate_with(obs, r, m, dt_s); });
  }

 private:
  Evaluation evaluate_with(const Obs& obs, const ReferenceN<T, N>& r, const MeasurementN<T, N>& m,
                           T dt_s) const noexcept {
    auto fault = [](unsigned f) {
      Evaluation ev{};
      ev.fault = f;
      return ev;
    };
    for (const T d : r.derivatives)
      if (!std::isfinite(d)) return fault(kFaultReference);
    if (!std::isfinite(m.y)) return fault(kFaultMeasurement);
    std::array<T, N - 1> rates = m.rates;
    if constexpr (Obs::kEstimatesRate) {
      static_assert(std::same_as<decltype(obs.rate_estimates()), std::array<T, N - 1>>,
                    "a rate-estimating observer must estimate y', ..., y^(N-1) (LesoN<T, N>)");
      rates = obs.rate_estimates();
    } else {
      for (const T v : rates)
        if (!std::isfinite(v)) return fault(kFaultMeasurement);
    }
    std::array<T, N> e{};
    e[0] = r.derivatives[0] - m.y;
    for (std::size_t k = 1; k < N; ++k) e[k] = r.derivatives[k] - rates[k - 1];
    const T xd_n = r.derivatives[N];
    const ObserverSignals<T> sig{m.y, e[N - 1], xd_n, p_.b0, m.e3_model};
    const T s = p_.surface(e);
    const T e3_hat = obs.estimate(sig);
    T map_c = T(0);  // the one-step map's surface slope: N = 2's, else the Euler map
    if constexpr (N == 2) map_c = p_.surface.coefficients[0];
    const T v = held_rate(this->law_, s, HeldSample<T>{dt_s, map_c, e[N - 1]});
    const T u_raw = (p_.surface.derivative_plus(e, xd_n) + e3_hat - v) / p_.b0;
    if (!std::isfinite(e3_hat) || !std::isfinite(u_raw)) return fault(kFaultEstimate);
    return {sig, {e, s, e3_hat, u_raw, std::clamp(u_raw, -p_.u_max, p_.u_max)}, kFaultNone};
  }
};

}  // namespace adrcsm
