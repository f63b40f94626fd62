// adrcsm: the model observer (e3_hat from the plant's model), its parameters and their descriptor
// (observers.hpp has what every observer does).
#pragma once

#include <concepts>

#include "../observer_base.hpp"

namespace adrcsm {

/// The model observer's parameters: none.
struct ModelObserverParams {
  [[nodiscard]] ParamError validate() const noexcept { return {}; }
};
template <>
struct Describe<ModelObserverParams> {
  static constexpr const char* kKey = "model";
  static constexpr const char* kOwner = "model observer";
  static constexpr const char* kDoc = "e3_hat = the plant's true e3 (needs a plant that knows it)";
  static constexpr std::tuple<> kFields{};
};

/// Model-supplied disturbance: e3_hat = sig.e3_model, the -(g' + h) that the caller
/// computes from a known plant. Used to compare reaching laws with the observer removed.
template <std::floating_point T>
class ModelObserver : public detail::StatelessObserver<T, ModelObserverParams> {
 public:
  using detail::StatelessObserver<T, ModelObserverParams>::StatelessObserver;
  static constexpr bool kReadsModelE3 = true;
  T estimate(const ObserverSignals<T>& sig) const noexcept { return sig.e3_model; }
};

}  // namespace adrcsm
