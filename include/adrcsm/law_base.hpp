// adrcsm: what every reaching law is made of (laws/NAME.hpp has one law each).
//
// A reaching law is a small value type, templated on the scalar (float or double), that
// derives from LawBase<T, Params> and adds
//
//   law(s)               s' prescribed by the law (odd in s, s*law(s) < 0 for s != 0)
//   law.reaching_time(s0) time from s0 to s = 0 when the law holds exactly
//
// and, where it knows more of its own sampled form, two optional members read by
// sample_time_condition() and euler_cycle_note() below (a law without them has no
// condition and no note):
//
//   law.sample_time_condition(T)  a product of a parameter and T that must stay below 1
//   law.euler_cycle_note(T, d)    what `band` adds where the Euler map settles in a cycle
//
// Its Params struct has a Describe<Params> (describe.hpp) beside it: the key, the owner's
// name, the equation and the fields with their domains and units.
#pragma once

#include <cmath>
#include <concepts>

#include "describe.hpp"
#include "params.hpp"
#include "reaching_time.hpp"

namespace adrcsm {

/// A condition a law's sampled form puts on the sample time T: value < 1, value the
/// product of the law's parameter `param` and T (Gao's q T). No param: no condition.
template <std::floating_point T>
struct SampleTimeCondition {
  T value{T(0)};                ///< the product of the parameter and T, e.g. q T
  const char* param = nullptr;  ///< the parameter's key, e.g. "q"
  const char* why = "";         ///< "Gao's law needs 1 - q T > 0"
  /// Whether there is a condition and value breaks it (value >= 1, or NaN).
  [[nodiscard]] bool violated() const noexcept { return param && !(value < T(1)); }
};

/// What `band` says of a law's Euler map, as it is, settling in a cycle: `text`, with
/// "{low}" and "{high}" standing for the numbers low and high where it has them. No text:
/// nothing to say.
template <std::floating_point T>
struct EulerCycleNote {
  const char* text = nullptr;  ///< the note, or nullptr where there is none
  /// \var low
  /// The number "{low}" in text stands for.
  /// \var high
  /// The number "{high}" in text stands for.
  T low{T(0)}, high{T(0)};
};

/// The law's sample-time condition, none where it states none.
template <class L>
[[nodiscard]] SampleTimeCondition<typename L::Scalar> sample_time_condition(
    const L& law, typename L::Scalar dt) noexcept {
  if constexpr (requires { law.sample_time_condition(dt); })
    return law.sample_time_condition(dt);
  else
    return {};
}

/// The law's note on its Euler map's cycle at sample time dt under the disturbance d, none
/// where it has none.
template <class L>
[[nodiscard]] EulerCycleNote<typename L::Scalar> euler_cycle_note(const L& law,
                                                                  typename L::Scalar dt,
                                                                  typename L::Scalar d) noexcept {
  if constexpr (requires { law.euler_cycle_note(dt, d); })
    return law.euler_cycle_note(dt, d);
  else
    return {};
}

/// What every law declares: its scalar, its parameters (validated on construction) and the
/// name errors use. A law derives from it, inherits its constructor and adds operator() and
/// reaching_time().
template <std::floating_point T, Described P>
class LawBase {
 public:
  using Scalar = T;                                          ///< float or double
  using Params = P;                                          ///< the law's parameter struct
  static constexpr const char* kName = Describe<P>::kOwner;  ///< the name errors use, e.g. "BRL"

  /// The law with parameters p; enforce()s p.validate().
  explicit LawBase(const P& p = {}) : p_(p) { enforce(p_.validate()); }
  /// The parameters the law was built with.
  [[nodiscard]] const P& params() const noexcept { return p_; }

 protected:
  P p_;  ///< the parameters, validated on construction
};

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

}  // namespace adrcsm
