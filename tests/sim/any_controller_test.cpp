// The type-erased controller's helpers over every observer of AllObservers.
#include "sim/any_controller.hpp"

#include <gtest/gtest.h>

#include <string>

#include "support/type_lists.hpp"

namespace {

template <class Obs>
class EveryObserver : public ::testing::Test {};
using Observers = adrcsm_test::TypesOf<adrcsm::AllObservers<double>>;
TYPED_TEST_SUITE(EveryObserver, Observers);

// An observer with a state that does not read the model's e3 estimates e3 + (b0 - b) u from
// the measurements, and figures name it by its owner ("RESO's estimate"); the others give 0
// or read the model's e3.
TYPED_TEST(EveryObserver, EstimateWordsSayWhatItsEstimateIs) {
  using Params = typename TypeParam::Params;
  const auto words = adrcsm::sim::estimate_words(Params{});
  const bool from_measurements = TypeParam::kStates > 0 && !TypeParam::kReadsModelE3;
  EXPECT_EQ(words.with_gain_gap, from_measurements);
  EXPECT_EQ(adrcsm::sim::observer_reads_model_e3(Params{}), TypeParam::kReadsModelE3);
  EXPECT_EQ(words.text.rfind("e3_hat", 0), 0u) << words.text;
  if (from_measurements) {
    EXPECT_EQ(words.text,
              std::string("e3_hat, ") + adrcsm::Describe<Params>::kOwner + "'s estimate");
  }
  // "e3_hat = 0" is said of a stateless observer that does not read the model's e3: its
  // estimate must then be 0 whatever the signals.
  if (words.text == "e3_hat = 0 (no observer)") {
    const TypeParam obs{Params{}};
    EXPECT_EQ(obs.estimate({.y = 1.5, .e2 = -2.0, .xd_ddot = 3.0, .b0 = 2.0, .e3_model = 4.0}),
              0.0);
  }
}

}  // namespace
