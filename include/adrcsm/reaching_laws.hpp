// adrcsm: reaching laws s' = -eps*K(s) and their reaching times.
//
// A reaching law prescribes how the sliding variable s returns to the surface s = 0. Each
// law has its own header, laws/NAME.hpp (its Params, their Describe and the class, on
// LawBase of law_base.hpp), and one entry in AllLaws below.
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
// loop's one-step map of s, band.hpp the analysis of that map.
#pragma once

#include "law_base.hpp"
#include "laws/brl.hpp"
#include "laws/crl.hpp"
#include "laws/dhrl.hpp"
#include "laws/erl.hpp"
#include "laws/gao.hpp"
#include "laws/prl.hpp"
#include "laws/sprl.hpp"

namespace adrcsm {

/// Every reaching law, in the order scenario files, the command and the docs list them.
/// A new law is its header under laws/, included here, and its entry in this list.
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
