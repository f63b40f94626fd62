// Every plant model of sim::AllPlants, read from its [plant] table: the keys its descriptor
// names, their defaults, a misspelt key, and the plant make_plant builds from them, whose
// channels the scenario records. A plant
// added to the list is covered here without an edit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <variant>

#include "scenario/factories.hpp"
#include "support/temp_dir.hpp"
#include "support/type_lists.hpp"

namespace adrcsm::scenario {
namespace {

using adrcsm_test::TempDir;

// A scenario whose [plant] table is `plant_lines` (model first), with one controller.
std::string scenario_text(const std::string& plant_lines) {
  return "name = \"plant\"\n[simulation]\nduration = 0.01\nsample_time = 1e-3\n\n[plant]\n" +
         plant_lines +
         "\n[reference]\nsignal = \"step\"\n\n[[controller]]\nname = \"C\"\nc1 = 10\n"
         "b0 = 1\nlaw = { type = \"crl\", epsilon = 5 }\n";
}

// `model = KEY` and a line for each required key of P (a number 1, a text "0"), or the
// model's own smallest table (Describe<P>::kRequiredExample) where generic values cannot
// meet its checks across keys (a linear plant's sizes and relative degree).
template <class P>
std::string required_lines() {
  std::string out = std::string("model = \"") + Describe<P>::kKey + "\"\n";
  if constexpr (requires { Describe<P>::kRequiredExample; })
    return out + Describe<P>::kRequiredExample;
  for_each_field<P>([&](const auto& f) {
    using F = std::decay_t<decltype(f)>;
    if constexpr (kIsNumberField<F> || kIsTextField<F>)
      if (f.required) out += std::string(f.name) + (kIsTextField<F> ? " = \"0\"\n" : " = 1\n");
  });
  return out;
}

std::string load_error(const TempDir& dir, const std::string& text) {
  try {
    load(dir.write("plant.toml", text));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

template <class T>
class PlantModels : public ::testing::Test {};
TYPED_TEST_SUITE(PlantModels, adrcsm_test::TypesOf<sim::AllPlants>);

TYPED_TEST(PlantModels, ItsRequiredKeysAloneGiveItsDefaultsAndAPlant) {
  using P = typename TypeParam::Params;
  TempDir dir;
  const Scenario sc = load(dir.write("plant.toml", scenario_text(required_lines<P>())));
  ASSERT_TRUE(std::holds_alternative<P>(sc.plant));
  const P& read = std::get<P>(sc.plant);
  const P defaults{};
  for_each_field<P>([&](const auto& f) {
    using F = std::decay_t<decltype(f)>;
    if constexpr (kIsNumberField<F> || kIsTextField<F> || kIsListField<F>)
      if (f.required) return;
    EXPECT_EQ(read.*(f.member), defaults.*(f.member)) << f.name;
  });
  const auto plant = make_plant(sc.plant);
  ASSERT_NE(plant, nullptr);
  EXPECT_GE(plant->channels(), 1);
  EXPECT_EQ(plant->initial_state().size(), plant->state_size());
  ASSERT_EQ(sc.channel_names.size(), static_cast<std::size_t>(plant->channels()));
  for (int c = 0; c < plant->channels(); ++c) {
    EXPECT_TRUE(std::isfinite(plant->nominal_b(c)));
    EXPECT_EQ(sc.channel_names[static_cast<std::size_t>(c)], plant->channel_name(c));
  }
}

TYPED_TEST(PlantModels, AMisspeltKeyIsAnErrorThatSuggestsIt) {
  using P = typename TypeParam::Params;
  TempDir dir;
  for_each_field<P>([&](const auto& f) {
    const std::string typo = std::string(f.name) + "z";
    const std::string error = load_error(dir, scenario_text(required_lines<P>() + typo + " = 1\n"));
    EXPECT_NE(error.find("plant." + typo + ": "), std::string::npos) << error;
    EXPECT_NE(error.find(std::string("did you mean \"") + f.name + "\""), std::string::npos)
        << error;
  });
}

TEST(PlantArrayField, TheWrongLengthAndABadElementAreErrorsOfX0) {
  TempDir dir;
  const std::string model = "model = \"paper-nominal\"\n";
  EXPECT_NE(load_error(dir, scenario_text(model + "x0 = [1]\n"))
                .find("plant.x0: expected an array of 2 numbers in (-inf, inf), finite"),
            std::string::npos);
  EXPECT_NE(load_error(dir, scenario_text(model + "x0 = [0, inf]\n"))
                .find("plant.x0: inf is outside the allowed range (-inf, inf), finite"),
            std::string::npos);
  sim::PaperPlantParams<sim::PaperPlantKind::kNominal> p;
  p.x0[1] = std::numeric_limits<double>::quiet_NaN();
  const ParamError e = validate_fields(p);
  ASSERT_TRUE(e);
  EXPECT_STREQ(e.name, "x0");
  EXPECT_STREQ(e.owner, "paper-nominal");
}

TEST(PlantTextField, ARequiredExpressionIsMissingByName) {
  TempDir dir;
  const std::string error = load_error(dir, scenario_text("model = \"expression\"\n"));
  EXPECT_NE(error.find("plant.h: missing; required, a string"), std::string::npos) << error;
}

}  // namespace
}  // namespace adrcsm::scenario
