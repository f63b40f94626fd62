// adrcsm simulator: every plant model a scenario can name, in one list.
//
// An entry T of AllPlants has
//   T::Params         its keys, with a Describe<T::Params> (kKey is the value of [plant] model)
//   a plant from them T::make(p), or a constructor T(const Params&) of a Plant
// and, where it needs them,
//   T::bind(p, parameters)           binds the [plant.parameters] to its expressions and
//                                    returns the names they use (throws ExpressionError)
//   p.validate()                     a check across fields, after every field is in range
//   T::problem(p)                    (key, message) of a problem across fields that is no
//                                    range (sizes that disagree), an empty key for none
//   Describe<T::Params>::kMoved      keys of earlier versions and where each went, with
//                                    kMovedWhy, why they went
// The scenario reader, the documentation's key tables, the fuzz dictionary and make_plant
// walk this list: a new plant is its header and one entry here.
#pragma once

#include <concepts>
#include <memory>
#include <variant>

#include "adrcsm/describe.hpp"
#include "adrcsm/type_list.hpp"
#include "joint_pair.hpp"
#include "paper_plants.hpp"
#include "state_space.hpp"

namespace adrcsm::sim {

/// The model "paper-nominal", "paper-matched" or "paper-unmatched": a PaperPlant of kind K.
template <PaperPlantKind K>
struct PaperPlantModel {
  using Params = PaperPlantParams<K>;  ///< its keys
  /// The plant.
  static std::unique_ptr<Plant> make(const Params& p) { return std::make_unique<PaperPlant>(p); }
};

/// An entry of AllPlants: described keys and a plant made from them.
template <class T>
concept PlantModel = Described<typename T::Params> &&(requires(const typename T::Params& p) {
  { T::make(p) } -> std::same_as<std::unique_ptr<Plant>>;
} || (std::derived_from<T, Plant> && std::constructible_from<T, const typename T::Params&>));

/// Every plant model, in the order the documentation lists them.
using AllPlants =
    TypeList<PaperPlantModel<PaperPlantKind::kNominal>, PaperPlantModel<PaperPlantKind::kMatched>,
             PaperPlantModel<PaperPlantKind::kUnmatched>, ExpressionPlant, JointPair,
             StateSpacePlant, TransferFunctionModel>;

/// The keys of one plant model: the alternative is the model.
using PlantConfig = ParamsVariant<AllPlants>::type;

namespace detail {
template <PlantModel... T>
constexpr bool valid_plants(TypeList<T...>) noexcept {
  return keys_unique<typename T::Params...>();
}
static_assert(valid_plants(AllPlants{}), "two plants in AllPlants share a key (kKey)");
}  // namespace detail

/// The plant that c describes.
inline std::unique_ptr<Plant> make_plant(const PlantConfig& c) {
  return std::visit(
      []<class P>(const P& p) -> std::unique_ptr<Plant> {
        using T = typename WithParams<P, AllPlants>::type;
        if constexpr (requires { T::make(p); })
          return T::make(p);
        else
          return std::make_unique<T>(p);
      },
      c);
}

}  // namespace adrcsm::sim
