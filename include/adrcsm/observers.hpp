// adrcsm: observers of the lumped disturbance e3.
//
// Error dynamics (docs/maths.md): e1' = e2, e2' = xd'' + e3 - b*u, e3 = -(g' + h), where
// g is the unmatched and h the matched uncertainty of x1' = x2 + g, x2' = h + b*u; with the
// model's b0 in place of b, what an observer estimates is e3 + (b0 - b)*u.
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

#include "observer_base.hpp"
#include "observers/leso.hpp"
#include "observers/model.hpp"
#include "observers/none.hpp"
#include "observers/reso.hpp"
#include "observers/usde.hpp"

namespace adrcsm {

/// Every observer, in the order scenario files, the command and the docs list them.
/// A new observer is its header under observers/, included here, and its entry in this list.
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
