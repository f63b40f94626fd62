// adrcsm: reaching laws held over a sample: the loop's one-step map, the sampled-safe cap
// (with its slope limit kappa) and the implicit discretisation, for every law.
//
// A controller sampled every T seconds holds its command over the sample. With e3 known,
// b0 = b and xd'' + e3 constant over the sample (the double-integrator error system), the
// surface s = c1 e1 + e2 follows exactly (docs/maths.md, "The loop's one-step map")
//
//   s[k+1] = s[k] - h e2[k] + G v[k],   G = T (1 + c1 T / 2),   h = (c1 T)^2 / 2,
//   e2[k+1] = (1 - c1 T) e2[k] + T v[k],
//
// where v is the s' the controller asks for. c1 = 0 is the Euler map s[k+1] = s[k] + T v.
// Where the law's step G |law(s)| exceeds the distance |p| to the surface, p = s - h e2, one
// sample carries s across s = 0: that is the chattering of the BRL and PRL at 1 kHz, whose
// slope is unbounded at s = 0 (docs/maths.md, "Sampled reaching laws").
//
// The sampled-safe cap, with k = min(kappa T, 1), kappa in (0, inf], and a layer w in [0, inf]:
//
//   safe(s) = law(s)             where law(s) moves p toward 0 and G |law(s)| <= L(|p|)
//           = -sgn(p) L(|p|) / G otherwise,        L(m) = max(k m, m - w)
//
// and L(m) = m (land p on 0) where p and s differ in sign (the drift alone would cross).
//
// Outside the layer (|p| > w) a sample may carry s to the layer's edge; within it the step is
// at most k |p|, so |v| <= kappa |p| (about kappa |s|): the slope measurement noise reaches
// the command with. kappa = inf (k = 1; the default) is the deadbeat cap, which lands on
// s = 0; so is w = 0 whatever kappa. w = inf (the default) limits the slope everywhere,
// |v| <= min(|law|, kappa |s|). recommended_kappa() and noise_layer() give the rule that
// with_recommended_cap() applies where kappa or the layer is not given: the scenario reader
// with the scenario's sensor, the C API, the MEX and Python without one (docs/maths.md, "The
// slope limit and the layer").
// The implicit (backward-Euler) discretisation of Acary, Brogliato and Huber asks instead
// for v = law(s[k+1]) on the same map: s[k+1] = z solves z = p + G law(z), a monotone scalar
// equation solved in closed form for CRL and Gao and by a bracketed root search otherwise.
// Both are odd, never carry p = s - h e2 (where the sample takes s with v = 0) across the
// surface in the model, and tend to the law as T -> 0; the cap also never carries s across
// (it lands where the drift would), the implicit step only where p keeps the side of s. Use them
// around any law:
//
//   adrcsm::SampledSafe law(adrcsm::Brl<double>({.epsilon = 100, .a = 0.5}));
//   adrcsm::SlidingModeController ctl({.c1 = 30}, law, adrcsm::Reso<double>({.omega0 = 10}));
//
// The controller passes the dt of update(), its c1 and the sample's e2. What holds is a
// statement about the model: noise, the observer's error and a gain mismatch are outside it.
// Nothing here allocates or throws.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <optional>

#include "reaching_laws.hpp"

namespace adrcsm {

/// The sample over which a command is held, and the one-step map of s it sets (see above).
template <std::floating_point T>
struct HeldSample {
  T dt{};  ///< hold period [s]; 0 (or not positive) is continuous time
  T c1{};  ///< surface slope [1/s] of the map's zero-order-hold terms; 0: the Euler map
  T e2{};  ///< e2 at the sample

  /// G = T (1 + c1 T / 2): how far one unit of s' held over the sample moves s.
  [[nodiscard]] T gain() const noexcept { return dt * (T(1) + c1 * dt / T(2)); }
  /// h e2 = (c1 T)^2 / 2 e2: how far s moves with v = 0 (the equivalent part's residue).
  [[nodiscard]] T drift() const noexcept {
    const T x = c1 * dt;
    return x * x / T(2) * e2;
  }
  /// s[k+1] for s' = v held over the sample (with a constant d left in s': v + d).
  [[nodiscard]] T next_s(T s, T v) const noexcept { return (s - drift()) + gain() * v; }
  /// e2[k+1] for s' = v held over the sample.
  [[nodiscard]] T next_e2(T v) const noexcept { return e2 + dt * (v - c1 * e2); }
};

/// How a law is turned into a sampled command.
enum class LawDiscretization {
  kExplicit,  ///< law(s[k]) (with the cap where safe is set)
  kImplicit,  ///< law(s[k+1]) on the one-step map (backward Euler)
};

/// A law's sampled form: the cap (safe, kappa) or the implicit discretisation.
template <std::floating_point T>
struct SampledParams {
  bool safe = false;  ///< the sampled-safe cap (explicit discretisation only)
  T kappa{std::numeric_limits<T>::infinity()};  ///< the cap's slope limit [1/s], (0, inf]
  T layer{std::numeric_limits<T>::infinity()};  ///< where the slope limit acts: |p| <= layer, p = s
                                                ///< less the sample's drift (s on the Euler map)
  LawDiscretization discretization{LawDiscretization::kExplicit};  ///< law(s[k]) or law(s[k+1])
  /// The first field outside its domain, or the cap asked for with the implicit step; no
  /// error otherwise.
  [[nodiscard]] ParamError validate() const noexcept;
  /// Whether the law has a sampled form at all (the cap or the implicit step): false is the
  /// law as published.
  [[nodiscard]] bool active() const noexcept {
    return safe || discretization == LawDiscretization::kImplicit;
  }
};

/// The fields of SampledParams (names, units, allowed ranges) for the readers and writers.
template <std::floating_point T>
struct Describe<SampledParams<T>>
    : Names<"", "sampled law", "the law held over a sample: cap or implicit step"> {
  using P = SampledParams<T>;  ///< the described struct
  /// The fields, in the order validate() checks them.
  static constexpr auto kFields = std::tuple{
      number_field("kappa", &P::kappa, Domain::kPositiveOrInf, "1/s",
                   "the cap's slope limit |v| <= kappa |s| within the layer (inf: 1/T, deadbeat)"),
      number_field("layer", &P::layer, Domain::kNonNegativeOrInf, "unit of s",
                   "half-width of the layer |s| <= layer the slope limit acts in; outside it a "
                   "sample may carry s to its edge (inf: everywhere; 0: deadbeat)"),
      choice_field(
          "discretization", &P::discretization,
          {{"explicit", LawDiscretization::kExplicit}, {"implicit", LawDiscretization::kImplicit}},
          "explicit: law(s[k]); implicit: law(s[k+1]) on the one-step map")};
};

template <std::floating_point T>
ParamError SampledParams<T>::validate() const noexcept {
  if (const ParamError e = validate_fields(*this)) return e;
  if (safe && discretization == LawDiscretization::kImplicit)
    return {"sampled law", "sampled_safe", 1.0,
            "false with discretization = implicit (the implicit step never crosses the surface "
            "by itself)"};
  return {};
}

namespace detail {

// -sgn(p) step / G, moved toward 0 until |G w| <= step holds as computed (one or two ulps), so
// that with step <= |p| the sample never carries p across 0.
template <std::floating_point T>
T step_toward(T p, T G, T step) noexcept {
  T w = -sgn(p) * (step / G);
  for (int i = 0; i < 4 && std::abs(G * w) > step; ++i) w = std::nextafter(w, T(0));
  return w;
}

}  // namespace detail

/// The law's s' capped over the held sample h with slope limit kappa within the layer (see
/// above). dt = 0 (or not positive) is continuous time and gives law(s). With c1 = 0 and
/// kappa = inf it is the Euler cap: |dt * result| <= |s| as computed, so s + dt * result
/// never has the sign opposite to s.
template <ReachingLaw L>
typename L::Scalar capped_rate(
    const L& law, typename L::Scalar s, const HeldSample<typename L::Scalar>& h,
    typename L::Scalar kappa = std::numeric_limits<typename L::Scalar>::infinity(),
    typename L::Scalar layer = std::numeric_limits<typename L::Scalar>::infinity()) noexcept {
  using T = typename L::Scalar;
  const T v = law(s);
  if (!(h.dt > T(0))) return v;
  const T G = h.gain();
  const T p = s - h.drift();
  const T m = std::abs(p);
  // Where the drift alone carries s across (p and s of opposite signs), land p on 0.
  const T step = std::signbit(p) != std::signbit(s)
                     ? m
                     : std::max(std::min(kappa * h.dt, T(1)) * m, m - layer);
  if (v * p < T(0) && std::abs(G * v) <= step) return v;
  return detail::step_toward(p, G, step);
}

/// kappa = 5 c1: within the layer the reaching mode s' = -kappa s is five times faster than
/// the sliding mode e1' = -c1 e1, so the tracking error follows the surface's dynamics
/// (docs/maths.md, "The slope limit and the layer").
template <std::floating_point T>
constexpr T recommended_kappa(T c1) noexcept {
  return T(5) * c1;
}

/// What a sensor adds to the measured y and y': quantisation steps and noise sds.
template <std::floating_point T>
struct SensorNoise {
  T y_step{};      ///< quantisation step of y [output units]
  T y_sd{};        ///< sd of y's Gaussian noise [output units]
  T y_dot_step{};  ///< quantisation step of y' [output units / s]
  T y_dot_sd{};    ///< sd of y''s Gaussian noise [output units / s]
};

/// The reach of the measurement noise in s = c1 e1 + e2: half of each quantisation step
/// (the largest rounding) and three standard deviations of the Gaussian part,
///   w = (c1 y_step + y_dot_step) / 2 + 3 sqrt((c1 y_sd)^2 + y_dot_sd^2);
/// 0 for a noise-free sensor (the deadbeat cap).
template <std::floating_point T>
T noise_layer(T c1, const SensorNoise<T>& n) noexcept {
  return (c1 * n.y_step + n.y_dot_step) / T(2) + T(3) * std::hypot(c1 * n.y_sd, n.y_dot_sd);
}

/// The cap's kappa and layer where they were not given (docs/maths.md, "The slope limit and
/// the layer"): kappa absent is recommended_kappa(c1) (inf without a surface slope, c1 = 0:
/// the deadbeat cap); the layer absent is inf when kappa is given (or c1 = 0) and otherwise
/// noise_layer(c1, noise), 0 without noise. A law without the cap is returned as it is.
template <std::floating_point T>
SampledParams<T> with_recommended_cap(SampledParams<T> p, bool kappa_given, bool layer_given, T c1,
                                      const SensorNoise<T>& noise) noexcept {
  if (!p.safe) return p;
  if (!kappa_given && c1 > T(0)) p.kappa = recommended_kappa(c1);
  if (!layer_given)
    p.layer =
        kappa_given || !(c1 > T(0)) ? std::numeric_limits<T>::infinity() : noise_layer(c1, noise);
  return p;
}

/// The Euler cap with kappa = inf: capped_rate(law, s, {dt}, inf).
template <ReachingLaw L>
typename L::Scalar sampled_safe_rate(const L& law, typename L::Scalar s,
                                     typename L::Scalar dt) noexcept {
  using T = typename L::Scalar;
  return capped_rate(law, s, HeldSample<T>{dt, T(0), T(0)}, std::numeric_limits<T>::infinity());
}

// ---------------------------------------------------------------------------------------
// The implicit step: z = p + G law(z). For p > 0, phi(z) = z - G law(z) - p increases
// strictly on (0, p] (every law is odd and non-increasing), from G law(0+) - p to
// -G law(p) > 0. A law that jumps at 0 (CRL, ERL, Gao: |law(0+)| = J > 0) has z = 0 for
// |p| <= G J: the sample lands on the surface, v = -p / G.

/// Closed forms of the implicit rate for |p| > G J (nothing for a law without one).
template <class L, std::floating_point T>
std::optional<T> implicit_closed_form(const L&, T, T) noexcept {
  return std::nullopt;
}
/// CRL: z = p - G eps sgn(p), so v = -eps sgn(p).
template <std::floating_point T>
std::optional<T> implicit_closed_form(const Crl<T>& law, T p, T) noexcept {
  return -law.params().epsilon * sgn(p);
}
/// Gao: z (1 + G q) = p - G eps sgn(p), v = -(q |z| + eps) sgn(p).
template <std::floating_point T>
std::optional<T> implicit_closed_form(const Gao<T>& law, T p, T G) noexcept {
  const auto& c = law.params();
  const T z = (std::abs(p) - G * c.epsilon) / (T(1) + G * c.q);
  return -(c.q * z + c.epsilon) * sgn(p);
}

/// Iterations of the bracketed root search: Illinois regula falsi, a bisection every third
/// step, so the bracket halves at least every three and the search ends after at most this
/// many law evaluations with the bracket at the resolution of T (or sooner).
inline constexpr int kImplicitMaxIterations = 3 * std::numeric_limits<double>::digits + 30;

/// The law's s' in the implicit discretisation over the held sample h (see above): the v
/// with s[k+1] = p + G v and v = law(s[k+1]). dt = 0 is continuous time and gives law(s).
template <ReachingLaw L>
typename L::Scalar implicit_rate(const L& law, typename L::Scalar s,
                                 const HeldSample<typename L::Scalar>& h) noexcept {
  using T = typename L::Scalar;
  if (!(h.dt > T(0))) return law(s);
  const T G = h.gain();
  const T p = s - h.drift();
  const T m = std::abs(p);
  const T jump = std::abs(law(std::numeric_limits<T>::min()));  // |law(0+)|
  if (!(m > G * jump)) return m == T(0) ? T(0) : detail::step_toward(p, G, m);
  if (const auto v = implicit_closed_form(law, p, G)) return *v;
  if (!std::isfinite(m)) return law(s);
  // Root of phi(z) = z - G law(z) - m on (lo, hi] = (0, m], phi(lo) < 0 < phi(hi).
  T lo = T(0), hi = m;
  T f_lo = G * jump - m, f_hi = -G * law(m);
  int side = 0;
  for (int i = 0; i < kImplicitMaxIterations; ++i) {
    T z = (i % 3 == 2) ? lo + (hi - lo) / T(2) : lo - f_lo * (hi - lo) / (f_hi - f_lo);
    if (!(z > lo && z < hi)) z = lo + (hi - lo) / T(2);
    if (!(z > lo && z < hi) || hi - lo <= std::numeric_limits<T>::epsilon() * m) break;
    const T f = z - G * law(z) - m;
    if (f == T(0)) {
      lo = hi = z;
      break;
    }
    if (f < T(0)) {
      lo = z;
      f_lo = f;
      if (side == -1) f_hi /= T(2);
      side = -1;
    } else {
      hi = z;
      f_hi = f;
      if (side == 1) f_lo /= T(2);
      side = 1;
    }
  }
  // phi(hi) >= 0: the step to s[k+1] = hi (on p's side, never across the surface) asks no
  // more than law(hi); hi is within the bracket's width of the root. v = -sgn(p) (m - hi) / G,
  // moved toward 0 so that the computed s[k+1] keeps p's side.
  return detail::step_toward(p, G, m - hi);
}

/// What `law` asks for over the held sample h, as `p` sets it.
template <ReachingLaw L>
typename L::Scalar sampled_rate(const L& law, typename L::Scalar s,
                                const HeldSample<typename L::Scalar>& h,
                                const SampledParams<typename L::Scalar>& p) noexcept {
  if (p.discretization == LawDiscretization::kImplicit) return implicit_rate(law, s, h);
  return p.safe ? capped_rate(law, s, h, p.kappa, p.layer) : law(s);
}

/// A law with its sampled form, chosen at run time (SampledParams{} is the law itself, bit
/// for bit). operator() is the continuous law; sampled(s, h) is what a controller holding
/// its command over the sample h asks for.
template <ReachingLaw L>
class SampledSafe {
 public:
  using Scalar = typename L::Scalar;              ///< the law's float or double
  using T = Scalar;                               ///< Scalar
  using Params = typename L::Params;              ///< the law's parameters
  static constexpr const char* kName = L::kName;  ///< the law's name

  /// The law with the deadbeat cap (enabled) or as it is.
  explicit SampledSafe(const L& law = L(), bool enabled = true) noexcept
      : law_(law), sampled_{.safe = enabled} {}
  /// The law in the sampled form `sampled`; enforce()s sampled.validate().
  SampledSafe(const L& law, const SampledParams<T>& sampled) : law_(law), sampled_(sampled) {
    enforce(sampled_.validate());
  }

  /// The law's parameters.
  [[nodiscard]] const Params& params() const noexcept { return law_.params(); }
  /// The law itself.
  const L& law() const noexcept { return law_; }
  /// The sampled form.
  const SampledParams<T>& sampled_params() const noexcept { return sampled_; }
  /// Whether the cap is on (SampledParams::safe).
  [[nodiscard]] bool enabled() const noexcept { return sampled_.safe; }

  /// The continuous law, law(s).
  [[nodiscard]] T operator()(T s) const noexcept { return law_(s); }
  /// What a controller holding its command over the sample h asks for: sampled_rate().
  [[nodiscard]] T sampled(T s, const HeldSample<T>& h) const noexcept {
    return sampled_rate(law_, s, h, sampled_);
  }
  /// The Euler map's form (c1 = 0).
  [[nodiscard]] T sampled(T s, T dt) const noexcept {
    return sampled(s, HeldSample<T>{dt, T(0), T(0)});
  }
  /// The continuous law's reaching time: the sampled forms change nothing as T -> 0.
  [[nodiscard]] ReachingTime<T> reaching_time(T s0) const noexcept {
    return law_.reaching_time(s0);
  }

 private:
  L law_;
  SampledParams<T> sampled_;
};

/// A law that knows what it asks for when held over a sample.
template <class L>
concept SampledReachingLaw = ReachingLaw<L> &&
    requires(const L& law, typename L::Scalar s, const HeldSample<typename L::Scalar>& h) {
  { law.sampled(s, h) } -> std::same_as<typename L::Scalar>;
};

/// s' that `law` asks for with the command held over the sample h (dt = 0: continuous time).
template <ReachingLaw L>
typename L::Scalar held_rate(const L& law, typename L::Scalar s,
                             const HeldSample<typename L::Scalar>& h) noexcept {
  if constexpr (SampledReachingLaw<L>) {
    return law.sampled(s, h);
  } else {
    return law(s);
  }
}

/// The Euler map's form: held_rate(law, s, {dt}).
template <ReachingLaw L>
typename L::Scalar held_rate(const L& law, typename L::Scalar s, typename L::Scalar dt) noexcept {
  using T = typename L::Scalar;
  return held_rate(law, s, HeldSample<T>{dt, T(0), T(0)});
}

}  // namespace adrcsm
