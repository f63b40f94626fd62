// adrcsm: the model observer (e3_hat from the plant's model), its parameters and their descriptor
// (observers.hpp has what every observer does).
#pragma once

#include <concepts>

#include "../observer_base.hpp"

namespace adrcsm {

/// The model observer's parameters: none.
struct ModelObserverParams {
  /// No fields: never an error.
  [[nodiscard]] ParamError validate() const noexcept { return {}; }
};
/// ModelObserverParams for the readers and writers: key, owner and doc line; no fields.
template <>
struct Describe<ModelObserverParams>
    : Names<"model", "model observer",
            "e3_hat = the plant's true e3 (needs a plant that knows it)"> {
  /// No fields.
  static constexpr std::tuple<> kFields{};
};

/// Model-supplied disturbance: e3_hat = sig.e3_model, the -(g' + h) that the caller
/// computes from a known plant. Used to compare reaching laws with the observer removed.
template <std::floating_point T>
class ModelObserver : public detail::StatelessObserver<T, ModelObserverParams> {
 public:
  using detail::StatelessObserver<T, ModelObserverParams>::StatelessObserver;
  static constexpr bool kReadsModelE3 = true;  ///< estimate() reads sig.e3_model
  /// e3_hat = sig.e3_model.
  [[nodiscard]] T estimate(const ObserverSignals<T>& sig) const noexcept { return sig.e3_model; }
};

}  // namespace adrcsm
