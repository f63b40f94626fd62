// adrcsm: reaching laws s' = -eps*K(s) and their reaching times.
//
// A reaching law prescribes how the sliding variable s returns to the surface s = 0.
// Each law here is a small value type, templated on the scalar (float or double):
//
//   law(s)               s' prescribed by the law (odd in s, s*law(s) < 0 for s != 0)
//   law.reaching_time(s0) time from s0 to s = 0 when the law holds exactly
//
// The controller asks for s' = law(s), i.e. it adds -law(s) = eps*K(s) to the command.
// Laws (Zhang et al. 2022, section 2; equations restated with signs in docs/maths.md):
//
//   CRL   K = sgn(s)
//   PRL   K = |s|^alpha sgn(s)
//   ERL   K = sgn(s) / (alpha + (1 - alpha) exp(-beta |s|^p))        (Fallaha form)
//   SPRL  K = fal(s, alpha, delta)
//   DHRL  s' = -k1 tanh(a s) - k2 sinh(b s)                          (reading; literal
//         variant s' = -k1 tanh(a s) - k2 s cosh(b s) on request)
//   BRL   K = B(s), the brachistochrone (cycloid) function
//   Gao   s' = -q s - eps sgn(s), Gao's discrete-time law (the classical sampled baseline)
//
// sampled.hpp adds the sampled forms every law accepts (the cap, the implicit step) on the
// loop's one-step map of s, band.hpp the analysis of that map. A law that knows more of its
// own sampled form says it through two optional members, read by sample_time_condition()
// and euler_cycle_note() below (a law without them has no condition and no note):
//
//   law.sample_time_condition(T)  a product of a parameter and T that must stay below 1
//   law.euler_cycle_note(T, d)    what `band` adds where the Euler map settles in a cycle
#pragma once

#include <cmath>
#include <concepts>
#include <numbers>

#include "describe.hpp"
#include "params.hpp"
#include "reaching_time.hpp"

namespace adrcsm {

/// A condition a law's sampled form puts on the sample time T: value < 1, value the
/// product of the law's parameter `param` and T (Gao's q T). No param: no condition.
template <std::floating_point T>
struct SampleTimeCondition {
  T value{T(0)};
  const char* param = nullptr;  ///< the parameter's key, e.g. "q"
  const char* why = "";         ///< "Gao's law needs 1 - q T > 0"
  bool violated() const noexcept { return param && !(value < T(1)); }
};

/// What `band` says of a law's Euler map, as it is, settling in a cycle: `text`, with
/// "{low}" and "{high}" standing for the numbers low and high where it has them. No text:
/// nothing to say.
template <std::floating_point T>
struct EulerCycleNote {
  const char* text = nullptr;
  T low{T(0)}, high{T(0)};
};

/// The law's sample-time condition, none where it states none.
template <class L>
SampleTimeCondition<typename L::Scalar> sample_time_condition(const L& law,
                                                              typename L::Scalar dt) noexcept {
  if constexpr (requires { law.sample_time_condition(dt); })
    return law.sample_time_condition(dt);
  else
    return {};
}

/// The law's note on its Euler map's cycle at sample time dt under the disturbance d, none
/// where it has none.
template <class L>
EulerCycleNote<typename L::Scalar> euler_cycle_note(const L& law, typename L::Scalar dt,
                                                    typename L::Scalar d) noexcept {
  if constexpr (requires { law.euler_cycle_note(dt, d); })
    return law.euler_cycle_note(dt, d);
  else
    return {};
}

// ---------------------------------------------------------------------------------------
/// CRL, constant-rate reaching law: s' = -eps sgn(s).
template <std::floating_point T>
struct CrlParams {
  T epsilon{T(5)};  ///< gain [units of s per second], (0, inf)
  ParamError validate() const noexcept { return validate_fields(*this); }
};

template <std::floating_point T>
struct Describe<CrlParams<T>> {
  using P = CrlParams<T>;
  static constexpr const char* kKey = "crl";
  static constexpr const char* kOwner = "CRL";
  static constexpr const char* kDoc = "constant-rate law s' = -eps sgn(s)";
  static constexpr auto kFields =
      std::tuple{number_field("epsilon", &P::epsilon, Domain::kPositive, "(unit of s)/s", "gain")};
};

template <std::floating_point T>
class Crl {
 public:
  using Scalar = T;
  using Params = CrlParams<T>;
  static constexpr const char* kName = Describe<Params>::kOwner;

  explicit Crl(const Params& p = {}) : p_(p) { enforce(p_.validate()); }
  const Params& params() const noexcept { return p_; }

  T operator()(T s) const noexcept { return -p_.epsilon * sgn(s); }
  /// t_r = |s0| / eps.
  ReachingTime<T> reaching_time(T s0) const noexcept {
    return ReachingTime<T>::finite(std::abs(s0) / p_.epsilon);
  }
  /// Undisturbed, the Euler map's 2-cycle s, s - eps T sgn(s) is set by where s arrives.
  EulerCycleNote<T> euler_cycle_note(T dt, T d) const noexcept {
    if (d != T(0)) return {};
    return {
        "CRL's 2-cycle depends on the phase at which s arrives: its band lies between eps T "
        "/ 2 = {low} and eps T = {high}; this s0 gives the value above",
        p_.epsilon * dt / T(2), p_.epsilon * dt};
  }

 private:
  Params p_;
};

// ---------------------------------------------------------------------------------------
/// PRL, power-rate reaching law: s' = -eps |s|^alpha sgn(s).
template <std::floating_point T>
struct PrlParams {
  T epsilon{T(5)};  ///< gain [(units of s)^(1-alpha) per second], (0, inf)
  T alpha{T(0.5)};  ///< power, (0, 1)
  ParamError validate() const noexcept { return validate_fields(*this); }
};

template <std::floating_point T>
struct Describe<PrlParams<T>> {
  using P = PrlParams<T>;
  static constexpr const char* kKey = "prl";
  static constexpr const char* kOwner = "PRL";
  static constexpr const char* kDoc = "power-rate law s' = -eps |s|^alpha sgn(s)";
  static constexpr auto kFields = std::tuple{
      number_field("epsilon", &P::epsilon, Domain::kPositive, "(unit of s)^(1-alpha)/s", "gain"),
      number_field("alpha", &P::alpha, Domain::kOpenUnit, "", "power of |s|")};
};

template <std::floating_point T>
class Prl {
 public:
  using Scalar = T;
  using Params = PrlParams<T>;
  static constexpr const char* kName = Describe<Params>::kOwner;

  explicit Prl(const Params& p = {}) : p_(p) { enforce(p_.validate()); }
  const Params& params() const noexcept { return p_; }

  T operator()(T s) const noexcept {
    return -p_.epsilon * std::pow(std::abs(s), p_.alpha) * sgn(s);
  }
  /// t_r = |s0|^(1 - alpha) / (eps (1 - alpha)).
  ReachingTime<T> reaching_time(T s0) const noexcept {
    const T q = T(1) - p_.alpha;
    return ReachingTime<T>::finite(std::pow(std::abs(s0), q) / (p_.epsilon * q));
  }

 private:
  Params p_;
};

// ---------------------------------------------------------------------------------------
/// ERL, exponential reaching law (Fallaha et al., IEEE TIE 58(2), 2011):
/// s' = -eps sgn(s) / D(s), D(s) = alpha + (1 - alpha) exp(-beta |s|^p).
/// Far from the surface D -> alpha (rate eps/alpha); at the surface D = 1 (rate eps).
/// Reading: the extracted eq. 6 of the paper also seems to carry |s|^alpha; its own
/// reaching-time eq. 8 fits this form, which is the one implemented.
template <std::floating_point T>
struct ErlParams {
  T epsilon{T(5)};  ///< gain [units of s per second], (0, inf)
  T alpha{T(0.5)};  ///< floor of D, (0, 1)
  T beta{T(2)};     ///< decay rate [(units of s)^-p], (0, inf)
  T p{T(1)};        ///< exponent of |s|, (0, inf)
  ParamError validate() const noexcept { return validate_fields(*this); }
};

template <std::floating_point T>
struct Describe<ErlParams<T>> {
  using P = ErlParams<T>;
  static constexpr const char* kKey = "erl";
  static constexpr const char* kOwner = "ERL";
  static constexpr const char* kDoc =
      "exponential law s' = -eps sgn(s) / (alpha + (1 - alpha) exp(-beta |s|^p))";
  static constexpr auto kFields = std::tuple{
      number_field("epsilon", &P::epsilon, Domain::kPositive, "(unit of s)/s", "gain"),
      number_field("alpha", &P::alpha, Domain::kOpenUnit, "", "floor of the denominator"),
      number_field("beta", &P::beta, Domain::kPositive, "(unit of s)^-p", "decay rate"),
      number_field("p", &P::p, Domain::kPositive, "", "exponent of |s|")};
};

template <std::floating_point T>
class Erl {
 public:
  using Scalar = T;
  using Params = ErlParams<T>;
  static constexpr const char* kName = Describe<Params>::kOwner;

  explicit Erl(const Params& p = {}) : p_(p) { enforce(p_.validate()); }
  const Params& params() const noexcept { return p_; }

  T denominator(T s) const noexcept {
    return p_.alpha + (T(1) - p_.alpha) * std::exp(-p_.beta * std::pow(std::abs(s), p_.p));
  }
  T operator()(T s) const noexcept { return -p_.epsilon * sgn(s) / denominator(s); }
  /// t_r = int_0^|s0| D(s) ds / eps; closed form for p = 1:
  /// (alpha |s0| + (1 - alpha)(1 - exp(-beta |s0|)) / beta) / eps.
  ReachingTime<T> reaching_time(T s0) const noexcept {
    const T m = std::abs(s0);
    if (m == T(0)) return ReachingTime<T>::finite(T(0));
    if (p_.p != T(1)) return ReachingTime<T>::no_closed_form();
    const T t =
        (p_.alpha * m + (T(1) - p_.alpha) * -std::expm1(-p_.beta * m) / p_.beta) / p_.epsilon;
    return ReachingTime<T>::finite(t);
  }

 private:
  Params p_;
};

// ---------------------------------------------------------------------------------------
/// SPRL, saturated power-rate law: s' = -eps fal(s, alpha, delta). Linear inside
/// |s| <= delta, so s decays exponentially there and never reaches 0 in finite time.
template <std::floating_point T>
struct SprlParams {
  T epsilon{T(5)};  ///< gain, (0, inf)
  T alpha{T(0.5)};  ///< power outside the linear band, (0, 1)
  T delta{T(0.5)};  ///< half-width of the linear band [units of s], (0, inf)
  ParamError validate() const noexcept { return validate_fields(*this); }
};

template <std::floating_point T>
struct Describe<SprlParams<T>> {
  using P = SprlParams<T>;
  static constexpr const char* kKey = "sprl";
  static constexpr const char* kOwner = "SPRL";
  static constexpr const char* kDoc = "saturated power-rate law s' = -eps fal(s, alpha, delta)";
  static constexpr auto kFields = std::tuple{
      number_field("epsilon", &P::epsilon, Domain::kPositive, "(unit of s)^(1-alpha)/s", "gain"),
      number_field("alpha", &P::alpha, Domain::kOpenUnit, "", "power outside the linear band"),
      number_field("delta", &P::delta, Domain::kPositive, "unit of s",
                   "half-width of the linear band")};
};

template <std::floating_point T>
class Sprl {
 public:
  using Scalar = T;
  using Params = SprlParams<T>;
  static constexpr const char* kName = Describe<Params>::kOwner;

  explicit Sprl(const Params& p = {}) : p_(p) { enforce(p_.validate()); }
  const Params& params() const noexcept { return p_; }

  T operator()(T s) const noexcept { return -p_.epsilon * fal(s, p_.alpha, p_.delta); }
  ReachingTime<T> reaching_time(T s0) const noexcept {
    if (s0 == T(0)) return ReachingTime<T>::finite(T(0));
    return ReachingTime<T>::asymptotic();
  }

 private:
  Params p_;
};

// ---------------------------------------------------------------------------------------
/// Which reading of the paper's DHRL eq. 11 to use.
enum class DhrlForm {
  kSinh,   ///< s' = -k1 tanh(a s) - k2 sinh(b s)    (reading: the default)
  kSCosh,  ///< s' = -k1 tanh(a s) - k2 s cosh(b s)  (the extracted text, literally)
};

/// DHRL, double hyperbolic reaching law. Near 0 it is linear (slope k1 a + k2 b, or
/// k1 a + k2 for kSCosh), so s reaches 0 only asymptotically.
template <std::floating_point T>
struct DhrlParams {
  T k1{T(5)};    ///< tanh gain [units of s per second], (0, inf)
  T k2{T(0.5)};  ///< hyperbolic gain [units of s per second], (0, inf)
  T a{T(1)};     ///< tanh slope [1/(units of s)], (0, inf)
  T b{T(1)};     ///< sinh/cosh slope [1/(units of s)], (0, inf)
  DhrlForm form{DhrlForm::kSinh};
  ParamError validate() const noexcept { return validate_fields(*this); }
};

template <std::floating_point T>
struct Describe<DhrlParams<T>> {
  using P = DhrlParams<T>;
  static constexpr const char* kKey = "dhrl";
  static constexpr const char* kOwner = "DHRL";
  static constexpr const char* kDoc = "double hyperbolic law s' = -k1 tanh(a s) - k2 sinh(b s)";
  static constexpr auto kFields = std::tuple{
      number_field("k1", &P::k1, Domain::kPositive, "(unit of s)/s", "tanh gain"),
      number_field("k2", &P::k2, Domain::kPositive, "(unit of s)/s", "hyperbolic gain"),
      number_field("a", &P::a, Domain::kPositive, "1/(unit of s)", "tanh slope"),
      number_field("b", &P::b, Domain::kPositive, "1/(unit of s)", "sinh (or cosh) slope"),
      choice_field("form", &P::form, {{"sinh", DhrlForm::kSinh}, {"s-cosh", DhrlForm::kSCosh}},
                   "k2 term: sinh(b s), or s cosh(b s) as the extracted text reads")};
};

template <std::floating_point T>
class Dhrl {
 public:
  using Scalar = T;
  using Params = DhrlParams<T>;
  static constexpr const char* kName = Describe<Params>::kOwner;

  explicit Dhrl(const Params& p = {}) : p_(p) { enforce(p_.validate()); }
  const Params& params() const noexcept { return p_; }

  T operator()(T s) const noexcept {
    const T hyper = p_.form == DhrlForm::kSinh ? std::sinh(p_.b * s) : s * std::cosh(p_.b * s);
    return -p_.k1 * std::tanh(p_.a * s) - p_.k2 * hyper;
  }
  ReachingTime<T> reaching_time(T s0) const noexcept {
    if (s0 == T(0)) return ReachingTime<T>::finite(T(0));
    return ReachingTime<T>::asymptotic();
  }

 private:
  Params p_;
};

// ---------------------------------------------------------------------------------------
/// B(s), the brachistochrone function, odd in s. For 0 <= s < 2a, on the cycloid
/// s = a (1 + cos u), B = a (sin u - u + pi); with v = pi - u = 2 asin(sqrt(s / 2a)),
///   B(s) = sqrt(s (2a - s)) + 2a asin(sqrt(s / 2a)),
/// the form evaluated here (no cancellation near s = 0). For s >= 2a, B = (pi/2) s.
/// B is continuous at 2a (value pi a) with slope tan(u/2): 0 from the left, pi/2 from
/// the right. Near 0, B ~ 2 sqrt(2 a |s|): an infinite slope, like PRL with alpha = 1/2.
template <std::floating_point T>
T brachistochrone(T s, T a) noexcept {
  const T m = std::abs(s);
  const T two_a = T(2) * a;
  T b;
  if (m >= two_a) {
    b = std::numbers::pi_v<T> / T(2) * m;
  } else {
    b = std::sqrt(m * (two_a - m)) + two_a * std::asin(std::sqrt(m / two_a));
  }
  return b * sgn(s);
}

/// BRL, brachistochrone reaching law: s' = -eps B(s).
template <std::floating_point T>
struct BrlParams {
  T epsilon{T(5)};  ///< gain [1/s], (0, inf)
  T a{T(0.5)};      ///< cycloid radius: the branch spans |s| < 2a [units of s], (0, inf)
  ParamError validate() const noexcept { return validate_fields(*this); }
};

template <std::floating_point T>
struct Describe<BrlParams<T>> {
  using P = BrlParams<T>;
  static constexpr const char* kKey = "brl";
  static constexpr const char* kOwner = "BRL";
  static constexpr const char* kDoc = "brachistochrone law s' = -eps B(s)";
  static constexpr auto kFields =
      std::tuple{number_field("epsilon", &P::epsilon, Domain::kPositive, "1/s", "gain"),
                 number_field("a", &P::a, Domain::kPositive, "unit of s",
                              "cycloid radius: the branch spans |s| < 2a")};
};

template <std::floating_point T>
class Brl {
 public:
  using Scalar = T;
  using Params = BrlParams<T>;
  static constexpr const char* kName = Describe<Params>::kOwner;

  explicit Brl(const Params& p = {}) : p_(p) { enforce(p_.validate()); }
  const Params& params() const noexcept { return p_; }

  T operator()(T s) const noexcept { return -p_.epsilon * brachistochrone(s, p_.a); }

  /// Theorem 1, with C = brl_constant():
  ///   |s0| <  2a: t_r = (1/eps) int_0^v0 sin(v)/(sin(v) + v) dv, v0 = 2 asin(sqrt(|s0|/2a))
  ///   |s0| >= 2a: t_r = (2 / (pi eps)) ln(|s0| / 2a) + C / eps
  ReachingTime<T> reaching_time(T s0) const noexcept {
    const double m = std::abs(static_cast<double>(s0));
    const double two_a = 2.0 * static_cast<double>(p_.a);
    const double eps = static_cast<double>(p_.epsilon);
    double t = 0.0;
    if (m == 0.0) {
      t = 0.0;
    } else if (m >= two_a) {
      t = 2.0 / (std::numbers::pi * eps) * std::log(m / two_a) + brl_constant() / eps;
    } else {
      const double v0 = 2.0 * std::asin(std::sqrt(m / two_a));
      t = detail::gauss_legendre(detail::brl_integrand, 0.0, v0) / eps;
    }
    return ReachingTime<T>::finite(static_cast<T>(t));
  }

 private:
  Params p_;
};

// ---------------------------------------------------------------------------------------
/// Gao's discrete reaching law (Gao, Wang and Homaifa, IEEE TIE 42(2), 1995):
/// s[k+1] = (1 - q T) s[k] - eps T sgn(s[k]), which is s' = -q s - eps sgn(s) held over
/// one sample T. It asks 1 - q T > 0; its quasi-sliding band is eps T / (2 - q T)
/// (docs/maths.md, "Sampled reaching laws").
template <std::floating_point T>
struct GaoParams {
  T epsilon{T(5)};  ///< switching gain [units of s per second], (0, inf)
  T q{T(10)};       ///< exponential rate [1/s], (0, inf); the sample time must satisfy q T < 1
  ParamError validate() const noexcept { return validate_fields(*this); }
};

template <std::floating_point T>
struct Describe<GaoParams<T>> {
  using P = GaoParams<T>;
  static constexpr const char* kKey = "gao";
  static constexpr const char* kOwner = "Gao";
  static constexpr const char* kDoc =
      "Gao's discrete law s[k+1] = (1 - q T) s[k] - eps T sgn(s[k]): s' = -q s - eps sgn(s)";
  static constexpr auto kFields = std::tuple{
      number_field("epsilon", &P::epsilon, Domain::kPositive, "(unit of s)/s", "switching gain"),
      number_field("q", &P::q, Domain::kPositive, "1/s",
                   "exponential rate; 1 - q T > 0 at sample time T")};
};

template <std::floating_point T>
class Gao {
 public:
  using Scalar = T;
  using Params = GaoParams<T>;
  static constexpr const char* kName = Describe<Params>::kOwner;

  explicit Gao(const Params& p = {}) : p_(p) { enforce(p_.validate()); }
  const Params& params() const noexcept { return p_; }

  T operator()(T s) const noexcept { return -p_.q * s - p_.epsilon * sgn(s); }
  /// t_r = ln(1 + q |s0| / eps) / q, the continuous law's time.
  ReachingTime<T> reaching_time(T s0) const noexcept {
    return ReachingTime<T>::finite(std::log1p(p_.q * std::abs(s0) / p_.epsilon) / p_.q);
  }
  /// The discrete law s[k+1] = (1 - q T) s[k] - eps T sgn(s[k]) is meant for q T < 1.
  SampleTimeCondition<T> sample_time_condition(T dt) const noexcept {
    return {p_.q * dt, "q", "Gao's law needs 1 - q T > 0"};
  }
  EulerCycleNote<T> euler_cycle_note(T, T) const noexcept {
    return {
        "samples_to_band is the first sample inside the band; the orbit approaches the cycle "
        "by a factor (1 - q T)^2 every two samples"};
  }

 private:
  Params p_;
};

// ---------------------------------------------------------------------------------------
/// What the controller needs of a reaching law.
template <class L>
concept ReachingLaw = std::floating_point<typename L::Scalar> &&
    requires(const L& law, typename L::Scalar s) {
  typename L::Params;
  { law(s) } -> std::same_as<typename L::Scalar>;
  { law.reaching_time(s) } -> std::same_as<ReachingTime<typename L::Scalar>>;
  { L::kName } -> std::convertible_to<const char*>;
  { law.params().validate() } -> std::same_as<ParamError>;
} && Described<typename L::Params>;

/// Every reaching law, in the order scenario files, the command and the docs list them.
/// A new law is added here, with its class and its Describe<Params> beside it.
template <std::floating_point T>
using AllLaws = TypeList<Crl<T>, Prl<T>, Erl<T>, Sprl<T>, Dhrl<T>, Brl<T>, Gao<T>>;

namespace detail {
// Constrained on the concept, so that a law that does not satisfy it is named in the
// compiler's message ("constraints not satisfied ... [with L = ...]") with the requirement
// it misses.
template <ReachingLaw L>
constexpr bool valid_law() noexcept {
  return true;
}
template <class... L>
constexpr bool valid_laws(TypeList<L...>) noexcept {
  return (valid_law<L>() && ...) && keys_unique<typename L::Params...>();
}
static_assert(valid_laws(AllLaws<double>{}) && valid_laws(AllLaws<float>{}),
              "two laws in AllLaws share a key (Describe<Params>::kKey)");
}  // namespace detail

}  // namespace adrcsm
