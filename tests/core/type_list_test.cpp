// The type-list tools of include/adrcsm/type_list.hpp that make lists (Concat, Product,
// VariantOf) or walk them (for_each_type, with_first_type), each checked against the result
// written out by hand; WithParams and ParamsVariant on the laws.
#include "adrcsm/type_list.hpp"

#include <gtest/gtest.h>

#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "adrcsm/reaching_laws.hpp"

namespace adrcsm {
namespace {

TEST(TypeList, ConcatKeepsTheOrderOfItsLists) {
  static_assert(std::is_same_v<ConcatT<TypeList<int>, TypeList<>, TypeList<char, double>>,
                               TypeList<int, char, double>>);
  static_assert(std::is_same_v<ConcatT<TypeList<>>, TypeList<>>);
  static_assert(std::is_same_v<ConcatT<>, TypeList<>>);  // no list at all: the empty one
}

TEST(TypeList, ProductListsEveryPairWithTheFirstListSlowest) {
  static_assert(std::is_same_v<ProductT<std::pair, TypeList<int, char>, TypeList<float, double>>,
                               TypeList<std::pair<int, float>, std::pair<int, double>,
                                        std::pair<char, float>, std::pair<char, double>>>);
  // An empty side makes no pair; one on each side makes one.
  static_assert(std::is_same_v<ProductT<std::pair, TypeList<>, TypeList<int>>, TypeList<>>);
  static_assert(std::is_same_v<ProductT<std::pair, TypeList<int>, TypeList<char>>,
                               TypeList<std::pair<int, char>>>);
}

TEST(TypeList, VariantOfHoldsEachTypeOfTheList) {
  using V = VariantOf<TypeList<int, std::string>>::type;
  static_assert(std::is_same_v<V, std::variant<int, std::string>>);
  V v = std::string("b");
  EXPECT_EQ(v.index(), 1u);
}

TEST(TypeList, ForEachTypeVisitsInOrderAndWithFirstTypeStopsAtTheFirstMatch) {
  const auto letter = []<class T>(std::type_identity<T>) {
    return std::is_same_v<T, int> ? 'i' : std::is_same_v<T, char> ? 'c' : 'd';
  };
  std::string seen;
  for_each_type(TypeList<int, char, double>{}, [&](auto t) { seen += letter(t); });
  EXPECT_EQ(seen, "icd");
  std::string first;
  const auto not_int = []<class T>(std::type_identity<T>) { return !std::is_same_v<T, int>; };
  EXPECT_TRUE(
      with_first_type(TypeList<int, char, double>{}, not_int, [&](auto t) { first += letter(t); }));
  EXPECT_EQ(first, "c");
  EXPECT_FALSE(with_first_type(TypeList<int>{}, not_int, [&](auto) { first += '!'; }));
  EXPECT_EQ(first, "c");
}

TEST(TypeList, WithParamsFindsTheLawOfAParamsStructAndParamsVariantHoldsTheirParams) {
  static_assert(std::is_same_v<WithParams<PrlParams<double>, AllLaws<double>>::type, Prl<double>>);
  static_assert(std::is_same_v<WithParams<CrlParams<float>, AllLaws<float>>::type, Crl<float>>);
  using V = ParamsVariant<TypeList<Crl<double>, Brl<double>>>::type;
  static_assert(std::is_same_v<V, std::variant<CrlParams<double>, BrlParams<double>>>);
  EXPECT_EQ(V(BrlParams<double>{}).index(), 1u);
}

}  // namespace
}  // namespace adrcsm
