// adrcsm: the band of any deterministic map, by iteration (band.hpp applies it to the sampled
// reaching laws). The map is iterated from x0 (s, or the pair s and e2 of the loop's one-step
// map); an orbit that repeats a value exactly is periodic from there on, and Brent's cycle
// detection finds the period with O(1) memory. An orbit that repeats no value within the budget
// is judged on its last quarter. Standard library only; nothing allocates or throws.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <type_traits>

namespace adrcsm {

/// Where a band comes from: a closed form (kClosedForm) or the iterated map (kIterated).
enum class BandMethod { kClosedForm, kIterated };

/// "closed-form" or "iterated".
constexpr const char* band_method_key(BandMethod m) noexcept {
  return m == BandMethod::kClosedForm ? "closed-form" : "iterated";
}

/// How the map settled.
enum class Settling {
  kSurface,     ///< s comes to the surface and stays (|s| <= tolerance), in finite time or not
  kPoint,       ///< s comes to rest off the surface: the disturbance balances the law there
  kCycle,       ///< s settles into a limit cycle of `cycle` samples
  kBounded,     ///< it crossed the surface but repeated no value within the sample budget:
                ///< band is the largest |s| of the budget's last quarter
  kNotSettled,  ///< it had not crossed or reached the surface within the sample budget
  kDiverged,    ///< |s| overflowed: the sampled map is unstable at this T
  kStalled,     ///< s stopped off the surface only because T |law(s) + d| is below the
                ///< resolution of s (|s| huge against the step): no band can be stated
};

/// "surface", "point", "cycle", "bounded", "not-settled", "diverged", "stalled".
constexpr const char* settling_key(Settling s) noexcept {
  switch (s) {
    case Settling::kSurface:
      return "surface";
    case Settling::kPoint:
      return "point";
    case Settling::kCycle:
      return "cycle";
    case Settling::kBounded:
      return "bounded";
    case Settling::kNotSettled:
      return "not-settled";
    case Settling::kDiverged:
      return "diverged";
    case Settling::kStalled:
      return "stalled";
  }
  return "";
}

/// What a band analysis found of an orbit: analyse_band() and iterate_band().
template <std::floating_point T>
struct SampledBand {
  T band = T(0);              ///< NaN when not settled, diverged or stalled
  long cycle = 0;             ///< period of the limit cycle in samples; 0 when there is none
  long samples_to_band = -1;  ///< first k with |s[k]| <= band; -1 when not found
  Settling settling = Settling::kSurface;     ///< how the map settled
  BandMethod method = BandMethod::kIterated;  ///< where band comes from
  long samples = 0;                           ///< map evaluations the analysis used
  T tolerance = T(0);                         ///< |s| <= tolerance counts as on the surface
  /// From exactly s0 the map lands on the surface, but from s0 (1 +- kKnifeEdge) it does not:
  /// band, cycle, settling and samples_to_band are then those of the nudged (generic) orbit.
  bool knife_edge = false;
};

/// The relative nudge of s0 that tells a knife edge from a surface the map really reaches.
template <std::floating_point T>
constexpr T kKnifeEdge = std::max(T(1e-7), T(16) * std::numeric_limits<T>::epsilon());

/// The budget and the tolerance of a band analysis.
struct BandOptions {
  long max_samples = 10000000;        ///< budget of map evaluations for each pass
  double relative_tolerance = 1e-12;  ///< of |s0|: |s| below it is on the surface
};

/// A point of the loop's one-step map: s and e2 at a sample.
template <std::floating_point T>
struct MapState {
  T s{};   ///< the sliding variable s
  T e2{};  ///< e2 = xd' - x1'
  /// Equal in s and in e2, exactly: what an orbit's repeat is.
  bool operator==(const MapState&) const = default;
};

namespace detail {

template <std::floating_point T>
T s_of(T s) noexcept {
  return s;
}
template <std::floating_point T>
T s_of(const MapState<T>& x) noexcept {
  return x.s;
}
template <std::floating_point T>
T scale_of(T s) noexcept {
  return std::abs(s);
}
template <std::floating_point T>
T scale_of(const MapState<T>& x) noexcept {
  return std::max(std::abs(x.s), std::abs(x.e2));
}
template <std::floating_point T>
bool finite_state(T s) noexcept {
  return std::isfinite(s);
}
template <std::floating_point T>
bool finite_state(const MapState<T>& x) noexcept {
  return std::isfinite(x.s) && std::isfinite(x.e2);
}

/// The first k <= max with |s[k]| <= limit, or -1.
template <class F, class X, std::floating_point T>
long first_within(const F& map, X x0, T limit, long max) noexcept {
  X x = x0;
  for (long k = 0; k <= max; ++k) {
    if (std::abs(s_of(x)) <= limit) return k;
    x = map(x);
  }
  return -1;
}

// The band with a relative slack of 1e-9, or 64 ulps where the type has fewer digits
// (float): a closed form and the floating-point map agree to a few ulps, not exactly.
template <std::floating_point T>
T within_band(T band, T tol) noexcept {
  const T slack = std::max(T(1e-9), T(64) * std::numeric_limits<T>::epsilon());
  return band * (T(1) + slack) + tol;
}

/// Where Brent's search for a repeat of the orbit from x0 ended.
struct Repeat {
  bool diverged = false;  ///< a state went non-finite
  bool found = false;     ///< the orbit repeated a value: lam is its period
  long lam = 1;           ///< the period found
  long evals = 1;         ///< map evaluations used
};

/// Brent: the hare runs ahead; the tortoise jumps to it at powers of two; at most
/// max_samples evaluations.
template <class F, class X>
Repeat find_repeat(const F& map, X x0, long max_samples) noexcept {
  Repeat r;
  long power = 1;
  X tortoise = x0, hare = map(x0);
  while (tortoise != hare) {
    if (!finite_state(hare)) {
      r.diverged = true;
      return r;
    }
    if (r.evals >= max_samples) return r;
    if (power == r.lam) {
      tortoise = hare;
      power *= 2;
      r.lam = 0;
    }
    hare = map(hare);
    ++r.lam;
    ++r.evals;
  }
  r.found = true;
  return r;
}

/// The band of an orbit that repeats with period lam: its largest |s| over the cycle.
template <class F, class X, std::floating_point T>
void cycle_band(const F& map, X x0, const Repeat& r, SampledBand<T>& out) noexcept {
  // mu: the first index of the cycle.
  X t = x0, h = x0;
  for (long i = 0; i < r.lam; ++i) h = map(h);
  long mu = 0;
  while (t != h) {
    t = map(t);
    h = map(h);
    ++mu;
  }
  T band = T(0);
  for (long i = 0; i < r.lam; ++i) {
    band = std::max(band, std::abs(s_of(t)));
    t = map(t);
  }
  out.samples = r.evals + 2 * (r.lam + mu);
  if (band <= out.tolerance) {
    out.band = T(0);
    out.settling = Settling::kSurface;
  } else {
    out.band = band;
    out.settling = r.lam == 1 ? Settling::kPoint : Settling::kCycle;
    out.cycle = r.lam == 1 ? 0 : r.lam;
  }
  out.samples_to_band = first_within(map, x0, within_band(out.band, out.tolerance), mu + r.lam);
  out.samples += out.samples_to_band;
}

/// No exact repetition within the budget. The orbit is "bounded" only if it recurs in the
/// last quarter with a steady amplitude: it crosses the surface there, and its largest |s|
/// there is that of the quarter before to 1 % (an orbit that drifts away keeps growing; one
/// that still converges keeps shrinking). Its band is then the largest |s| of the last
/// quarter. An orbit that ends within the tolerance has come to the surface.
template <class F, class X, std::floating_point T>
void unrepeated_band(const F& map, X x0, const BandOptions& opt, long evals,
                     SampledBand<T>& out) noexcept {
  const long half = opt.max_samples / 2, last = opt.max_samples - opt.max_samples / 4;
  X x = x0;
  T before = T(0), band = T(0), low = std::numeric_limits<T>::infinity();
  T before_low = std::numeric_limits<T>::infinity();
  long crossings = 0;
  for (long k = 1; k <= opt.max_samples; ++k) {
    const X next = map(x);
    if (k >= half && k < last) {
      before = std::max(before, std::abs(s_of(next)));
      before_low = std::min(before_low, std::abs(s_of(next)));
    }
    if (k >= last) {
      band = std::max(band, std::abs(s_of(next)));
      low = std::min(low, std::abs(s_of(next)));
      if (std::signbit(s_of(next)) != std::signbit(s_of(x))) ++crossings;
    }
    x = next;
  }
  const T s = s_of(x);
  out.samples = evals + opt.max_samples;
  const bool steady = std::abs(band - before) <= T(0.01) * before;
  const auto settle = [&](T b, Settling how) {
    out.band = b;
    out.settling = how;
    out.samples_to_band =
        first_within(map, x0, within_band(out.band, out.tolerance), opt.max_samples);
    out.samples += out.samples_to_band >= 0 ? out.samples_to_band : opt.max_samples;
  };
  // The zoh map only: s at rest to 1e-9 over the last quarter, without crossing, and its range
  // there at most half that of the quarter before, while e2 still converges (its mode decays
  // geometrically and reaches 0 only by underflow): a point. (A map of s alone that has not
  // repeated a value has not come to rest.)
  constexpr bool kPair = !std::is_floating_point_v<X>;
  if (kPair && std::abs(s) > out.tolerance && crossings == 0 && opt.max_samples >= 64 &&
      band - low <= within_band(band, T(0)) - band && band - low <= T(0.5) * (before - before_low))
    return settle(band, Settling::kPoint);
  if (std::abs(s) > out.tolerance && (crossings == 0 || !steady)) {
    out.band = std::numeric_limits<T>::quiet_NaN();
    out.settling = Settling::kNotSettled;
    return;
  }
  if (std::abs(s) <= out.tolerance && !(crossings > 0 && steady)) band = T(0);
  settle(band <= out.tolerance ? T(0) : band,
         band <= out.tolerance ? Settling::kSurface : Settling::kBounded);
}

}  // namespace detail

/// The band of any map x -> map(x) from x0, by iteration: x is s (a map of s alone) or a
/// MapState (the loop's one-step map, whose band is that of its s; the tolerance is then
/// relative to the larger of |s0| and |e2(0)|).
template <class F, class X>
auto iterate_band(const F& map, X x0, const BandOptions& opt = {}) noexcept
    -> SampledBand<decltype(detail::s_of(x0))> {
  using T = decltype(detail::s_of(x0));
  SampledBand<T> out;
  if (!detail::finite_state(x0)) {
    out.band = std::numeric_limits<T>::quiet_NaN();
    out.settling = Settling::kDiverged;
    return out;
  }
  out.tolerance = T(opt.relative_tolerance) * detail::scale_of(x0);
  if (x0 == X{} && map(x0) == X{}) {
    out.samples_to_band = 0;
    out.samples = 1;
    return out;
  }
  const detail::Repeat r = detail::find_repeat(map, x0, opt.max_samples);
  if (r.diverged) {
    out.band = std::numeric_limits<T>::quiet_NaN();
    out.settling = Settling::kDiverged;
    out.samples = r.evals;
  } else if (r.found) {
    detail::cycle_band(map, x0, r, out);
  } else {
    detail::unrepeated_band(map, x0, opt, r.evals, out);
  }
  return out;
}

}  // namespace adrcsm
