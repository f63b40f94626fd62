// GoogleTest type lists from the core's TypeLists, so that a typed test over "every law" or
// "every observer" covers a new one without an edit here.
#pragma once

#include <gtest/gtest.h>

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

}  // namespace adrcsm_test
