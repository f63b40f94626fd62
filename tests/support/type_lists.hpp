// GoogleTest type lists from the core's TypeLists, so that a typed test over "every law" or
// "every observer" covers a new one without an edit here.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "adrcsm/describe.hpp"
#include "adrcsm/reaching_laws.hpp"
#include "adrcsm/type_list.hpp"

namespace adrcsm_test {

template <class List>
struct GTestTypes;
template <class... Ts>
struct GTestTypes<adrcsm::TypeList<Ts...>> {
  using type = ::testing::Types<Ts...>;
};

/// ::testing::Types of the types of the given TypeLists, in order.
template <class... Lists>
using TypesOf = typename GTestTypes<adrcsm::ConcatT<Lists...>>::type;

/// Every law of the core, in double and then in float.
using LawsInBothPrecisions = TypesOf<adrcsm::AllLaws<double>, adrcsm::AllLaws<float>>;

/// The keys of the Params of the types of List, each between `quote`s, joined by ", ":
/// keys_text(AllLaws<double>{}) is "crl, prl, ...", as the errors that list them write it.
template <class List>
std::string keys_text(List list, const std::string& quote = "") {
  std::string out;
  adrcsm::for_each_type(list, [&]<class T>(std::type_identity<T>) {
    out += (out.empty() ? "" : ", ") + quote + adrcsm::Describe<typename T::Params>::kKey + quote;
  });
  return out;
}

}  // namespace adrcsm_test
