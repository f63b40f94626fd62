// adrcsm: the no-observer (e3_hat = 0), its parameters and their descriptor (observers.hpp has what
// every observer does).
#pragma once

#include <concepts>

#include "../observer_base.hpp"

namespace adrcsm {

/// The no-observer's parameters: none.
struct NoObserverParams {
  /// No fields: never an error.
  [[nodiscard]] ParamError validate() const noexcept { return {}; }
};
/// NoObserverParams for the readers and writers: key, owner and doc line; no fields.
template <>
struct Describe<NoObserverParams> : Names<"none", "no observer", "no observer: e3_hat = 0"> {
  /// No fields.
  static constexpr std::tuple<> kFields{};
};

/// No observer: e3_hat = 0 (the paper's plain "BRL" curves of Figs 7-10).
template <std::floating_point T>
class NoObserver : public detail::StatelessObserver<T, NoObserverParams> {
 public:
  using detail::StatelessObserver<T, NoObserverParams>::StatelessObserver;
  /// e3_hat = 0.
  [[nodiscard]] T estimate(const ObserverSignals<T>&) const noexcept { return T(0); }
};

}  // namespace adrcsm
