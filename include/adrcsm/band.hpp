// adrcsm: the band a sampled reaching law settles into.
//
// With the command held over samples of T seconds, e3 known and b0 = b, the surface follows
// one of two maps (sampled.hpp, HeldSample):
//
//   euler  s[k+1] = s[k] + T (law(s[k]) + d)
//   zoh    s[k+1] = s[k] - (c1 T)^2/2 e2[k] + T (1 + c1 T/2) (law(s[k]) + d),
//          e2[k+1] = e2[k] + T (law(s[k]) + d - c1 e2[k])
//
// where d is a matched disturbance left in s' (d = 0: the nominal map; a constant d = D is
// the worst constant load, and -D mirrors it: the laws are odd). zoh is the loop's exact
// one-step map for the double-integrator error system; euler is its c1 T -> 0 limit, the one
// the closed forms below are derived for. analyse_band() finds
//
//   band             the largest |s| the map keeps visiting once it has settled
//   cycle            the period in samples of the limit cycle it settles into (0: none)
//   samples_to_band  the first k with |s[k]| <= band (within the tolerance below)
//
// by iterating the map (iterate_band, band_iterate.hpp: Brent's cycle detection, O(1) memory),
// and report a closed form's band where one is derived (docs/maths.md, "Sampled reaching laws":
// CRL and PRL for d = 0, Gao's law) and the map settles into it. A sample with
// |s| <= relative_tolerance * |s0| counts as on the surface. Standard library only; nothing
// allocates or throws.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <optional>
#include <type_traits>

#include "band_iterate.hpp"
#include "sampled.hpp"

namespace adrcsm {

/// The sampled map of a law: s -> s + dt (held_rate(law, s, dt) + d) (the Euler map).
template <ReachingLaw L>
struct SampledMap {
  using T = typename L::Scalar;  ///< the law's float or double
  const L& law;                  ///< the law, by reference: it must outlive the map
  T dt;                          ///< sample time T [s]
  T d = T(0);                    ///< constant disturbance left in s'
  /// s[k+1] from s = s[k].
  [[nodiscard]] T operator()(T s) const noexcept { return s + dt * (held_rate(law, s, dt) + d); }
};

/// The loop's one-step map under zero-order hold (sampled.hpp, HeldSample): with s' = v + d
/// held over the sample, s -> s - h e2 + G (v + d) and e2 -> e2 + dt (v + d - c1 e2).
template <ReachingLaw L>
struct ZohMap {
  using T = typename L::Scalar;  ///< the law's float or double
  const L& law;                  ///< the law, by reference: it must outlive the map
  T dt;                          ///< sample time T [s]
  T c1;                          ///< surface slope [1/s]
  T d = T(0);                    ///< constant disturbance left in s'
  /// (s, e2) at k+1 from x at k.
  [[nodiscard]] MapState<T> operator()(const MapState<T>& x) const noexcept {
    const HeldSample<T> h{dt, c1, x.e2};
    const T v = held_rate(law, x.s, h) + d;
    return {h.next_s(x.s, v), h.next_e2(v)};
  }
};

// ---------------------------------------------------------------------------------------
// Closed forms (derived in docs/maths.md). Each gives the band and the cycle, or nothing where
// none is derived for these parameters.

/// A closed form's band, cycle and settling.
template <std::floating_point T>
struct BandForm {
  T band;             ///< the largest |s| of the cycle; 0 on the surface
  long cycle;         ///< the cycle's period in samples; 0 for none
  Settling settling;  ///< kSurface or kCycle
};

/// Any law without a derived form.
template <class L, std::floating_point T>
std::optional<BandForm<T>> band_closed_form(const L&, T, T, T) noexcept {
  return std::nullopt;
}

/// CRL, d = 0: from s0 the map steps by eps T to r in (0, eps T], then alternates between r
/// and r - eps T: band max(r, eps T - r), cycle 2; r = eps T lands on the surface.
template <std::floating_point T>
std::optional<BandForm<T>> band_closed_form(const Crl<T>& law, T dt, T d, T s0) noexcept {
  if (d != T(0)) return std::nullopt;
  const T step = dt * law.params().epsilon;
  if (s0 == T(0)) return BandForm<T>{T(0), 0, Settling::kSurface};
  T r = std::fmod(std::abs(s0), step);
  if (r == T(0)) return BandForm<T>{T(0), 0, Settling::kSurface};
  return BandForm<T>{std::max(r, step - r), 2, Settling::kCycle};
}

/// PRL, d = 0: the symmetric 2-cycle 2|s| = T eps |s|^alpha, |s| = (eps T / 2)^(1/(1-alpha)),
/// which attracts (multiplier (1 - 2 alpha)^2 < 1).
template <std::floating_point T>
std::optional<BandForm<T>> band_closed_form(const Prl<T>& law, T dt, T d, T s0) noexcept {
  if (d != T(0)) return std::nullopt;
  if (s0 == T(0)) return BandForm<T>{T(0), 0, Settling::kSurface};
  const auto& p = law.params();
  return BandForm<T>{std::pow(dt * p.epsilon / T(2), T(1) / (T(1) - p.alpha)), 2, Settling::kCycle};
}

/// Gao, q T < 1: the 2-cycle {|d|/q + w, |d|/q - w} (signed like d), w = eps T / (2 - q T),
/// when |d|/q < w; band |d|/q + w. It attracts: two steps multiply the distance by (1 - q T)^2.
template <std::floating_point T>
std::optional<BandForm<T>> band_closed_form(const Gao<T>& law, T dt, T d, T s0) noexcept {
  const auto& p = law.params();
  const T qT = p.q * dt;
  if (!(qT < T(1))) return std::nullopt;
  if (s0 == T(0) && d == T(0)) return BandForm<T>{T(0), 0, Settling::kSurface};
  const T w = p.epsilon * dt / (T(2) - qT);
  const T shift = std::abs(d) / p.q;
  if (!(shift < w)) return std::nullopt;
  return BandForm<T>{shift + w, 2, Settling::kCycle};
}

namespace detail {

// analyse_band() of the Euler map from exactly s0.
template <ReachingLaw L>
SampledBand<typename L::Scalar> analyse_euler(const L& law, typename L::Scalar dt,
                                              typename L::Scalar d, typename L::Scalar s0,
                                              const BandOptions& opt) noexcept {
  using T = typename L::Scalar;
  const SampledMap<L> map{law, dt, d};
  SampledBand<T> out = iterate_band(map, s0, opt);
  if (out.settling == Settling::kPoint) {
    // A balance: law(s) + d = 0 up to rounding. Stuck: the step is lost to rounding of s.
    T s = s0;  // the fixed point itself (within the evaluations Brent needed to find it)
    for (long k = 0; k < out.samples && map(s) != s; ++k) s = map(s);
    const T v = held_rate(law, s, dt);
    if (std::abs(v + d) > T(1e-6) * (std::abs(v) + std::abs(d))) {
      out.band = std::numeric_limits<T>::quiet_NaN();
      out.settling = Settling::kStalled;
      out.samples_to_band = -1;
      return out;
    }
  }
  const auto form = band_closed_form(law, dt, d, s0);
  if (!form || out.settling == Settling::kDiverged || out.settling == Settling::kStalled)
    return out;
  const T allowed = detail::within_band(form->band, out.tolerance) - form->band;
  const bool agrees = out.settling == form->settling && out.cycle == form->cycle &&
                      std::abs(out.band - form->band) <= allowed;
  if (!agrees && out.settling != Settling::kNotSettled) return out;
  out.method = BandMethod::kClosedForm;
  out.band = form->band <= out.tolerance ? T(0) : form->band;
  out.cycle = form->band <= out.tolerance ? 0 : form->cycle;
  out.settling = form->band <= out.tolerance ? Settling::kSurface : form->settling;
  if (!agrees) {
    out.samples_to_band = detail::first_within(
        map, s0, detail::within_band(out.band, out.tolerance), opt.max_samples);
    out.samples += out.samples_to_band >= 0 ? out.samples_to_band : opt.max_samples;
  }
  return out;
}

// `out` from s0, or, where it lands on the surface but s0 nudged by kKnifeEdge either way
// does not, the nudged orbit's analysis flagged as a knife edge. from(s) analyses from s.
// Whether the law is a sampled form that lands on the surface by design (the cap, the
// implicit step): its surface is no knife edge, and nudging s0 would only triple the cost.
template <class L>
bool lands_by_design(const L& law) noexcept {
  if constexpr (SampledReachingLaw<L>) {
    return law.sampled_params().active();
  } else {
    return false;
  }
}

template <std::floating_point T, class From>
SampledBand<T> generic_orbit(SampledBand<T> out, T s0, bool by_design, const From& from) noexcept {
  if (by_design || out.settling != Settling::kSurface || s0 == T(0)) return out;
  for (const T f : {T(1) + kKnifeEdge<T>, T(1) - kKnifeEdge<T>}) {
    SampledBand<T> nudged = from(s0 * f);
    if (nudged.settling != Settling::kSurface && std::isfinite(nudged.band) && nudged.band > T(0)) {
      nudged.knife_edge = true;
      nudged.samples += out.samples;
      return nudged;
    }
    out.samples += nudged.samples;
  }
  return out;
}

}  // namespace detail

/// The band of law's sampled map from s0 with the constant disturbance d. The map is always
/// iterated (it is what samples_to_band is counted on); where a closed form exists and the
/// iteration settles into the cycle it describes (or has not settled within the budget, as a
/// slow Gao orbit may not), the closed form's band is reported (method kClosedForm). Where the
/// map does something else from this s0 (a knife edge: PRL from 2^(1/(1-alpha)) times its band
/// lands on s = 0), the iterated result stands. A point where the map stops because its step is
/// below the resolution of s (T |law(s) + d| < ulp(s) / 2, not a balance of law and load) is
/// reported as kStalled. Where the orbit from exactly s0 lands on the surface but the orbits
/// from s0 (1 +- kKnifeEdge) do not, the nudged orbit is reported with knife_edge set.
template <ReachingLaw L>
SampledBand<typename L::Scalar> analyse_band(const L& law, typename L::Scalar dt,
                                             typename L::Scalar d, typename L::Scalar s0,
                                             const BandOptions& opt = {}) noexcept {
  using T = typename L::Scalar;
  return detail::generic_orbit(detail::analyse_euler(law, dt, d, s0, opt), s0,
                               detail::lands_by_design(law),
                               [&](T s) { return detail::analyse_euler(law, dt, d, s, opt); });
}

/// The band of law's one-step map over the held sample h from s0 and e2(0) = h.e2, with the
/// constant disturbance d. c1 = 0 is the Euler map: analyse_band(law, h.dt, d, s0, opt),
/// closed forms included. c1 > 0 iterates the zero-order-hold map (ZohMap) of s and e2, for
/// which no closed form is derived; a fixed point is a balance (law(s) + d = 0, e2 = 0) or
/// kStalled as above, and a knife edge is flagged as above.
template <ReachingLaw L>
SampledBand<typename L::Scalar> analyse_band(const L& law, const HeldSample<typename L::Scalar>& h,
                                             typename L::Scalar d, typename L::Scalar s0,
                                             const BandOptions& opt = {}) noexcept {
  using T = typename L::Scalar;
  if (h.c1 == T(0)) return analyse_band(law, h.dt, d, s0, opt);
  const ZohMap<L> map{law, h.dt, h.c1, d};
  auto from = [&](T s) {
    const MapState<T> x0{s, h.e2};
    SampledBand<T> out = iterate_band(map, x0, opt);
    if (out.settling == Settling::kPoint) {
      MapState<T> x = x0;
      long k = 0;
      for (; k < out.samples && !(map(x) == x); ++k) x = map(x);
      out.samples += k;
      const T v = held_rate(law, x.s, HeldSample<T>{h.dt, h.c1, x.e2});
      if (std::abs(v + d) > T(1e-6) * (std::abs(v) + std::abs(d))) {
        // An exact fixed point the step is lost at, or an orbit that only seemed at rest.
        out.band = std::numeric_limits<T>::quiet_NaN();
        out.settling = map(x) == x ? Settling::kStalled : Settling::kNotSettled;
        out.samples_to_band = -1;
      }
    }
    return out;
  };
  return detail::generic_orbit(from(s0), s0, detail::lands_by_design(law), from);
}

}  // namespace adrcsm
