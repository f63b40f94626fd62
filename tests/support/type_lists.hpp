// GoogleTest type lists from the core's TypeLists, so that a typed test over "every law" or
// "every observer" covers a new one without an edit here.
#pragma once

#include <gtest/gtest.h>

#include "adrcsm/describe.hpp"

namespace adrcsm_test {

template <class... Lists>
struct Concat;
template <class... A>
struct Concat<adrcsm::TypeList<A...>> {
  using type = adrcsm::TypeList<A...>;
};
template <class... A, class... B, class... Rest>
struct Concat<adrcsm::TypeList<A...>, adrcsm::TypeList<B...>, Rest...>
    : Concat<adrcsm::TypeList<A..., B...>, Rest...> {};

template <class List>
struct GTestTypes;
template <class... Ts>
struct GTestTypes<adrcsm::TypeList<Ts...>> {
  using type = ::testing::Types<Ts...>;
};

/// ::testing::Types of the types of the given TypeLists, in order.
template <class... Lists>
using TypesOf = typename GTestTypes<typename Concat<Lists...>::type>::type;

}  // namespace adrcsm_test
