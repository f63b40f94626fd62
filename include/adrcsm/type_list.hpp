// adrcsm: compile-time lists of types (the laws, the observers, the references) and the
// few things done with them: visit each, find one, join lists, pair two lists, make a
// variant. Standard library only.
#pragma once

#include <cstddef>
#include <type_traits>
#include <variant>

namespace adrcsm {

/// A compile-time list of types.
template <class... Ts>
struct TypeList {
  static constexpr std::size_t size = sizeof...(Ts);  ///< the number of types
};

/// Calls f(std::type_identity<T>{}) for every type T of the list, in order.
template <class... Ts, class F>
constexpr void for_each_type(TypeList<Ts...>, F&& f) {
  (f(std::type_identity<Ts>{}), ...);
}

/// Calls f(std::type_identity<T>{}) for the first type T of the list for which
/// pred(std::type_identity<T>{}) holds; returns whether there was one.
template <class... Ts, class Pred, class F>
constexpr bool with_first_type(TypeList<Ts...>, Pred&& pred, F&& f) {
  bool found = false;
  ((!found && pred(std::type_identity<Ts>{}) ? (found = true, void(f(std::type_identity<Ts>{})))
                                             : void()),
   ...);
  return found;
}

/// The types of the lists, one after the other.
template <class... Lists>
struct Concat;
/// No list: the empty list.
template <>
struct Concat<> {
  using type = TypeList<>;  ///< TypeList<>
};
/// One list: that list.
template <class... A>
struct Concat<TypeList<A...>> {
  using type = TypeList<A...>;  ///< the list itself
};
/// Two lists or more: the first two joined, then the rest.
template <class... A, class... B, class... Rest>
struct Concat<TypeList<A...>, TypeList<B...>, Rest...> : Concat<TypeList<A..., B...>, Rest...> {};
/// Concat<Lists...>::type.
template <class... Lists>
using ConcatT = typename Concat<Lists...>::type;

/// Every C<A, B> of A in As and B in Bs, A slowest: TypeList<C<A1, B1>, C<A1, B2>, ...>.
template <template <class, class> class C, class As, class Bs>
struct Product;
/// Product of two TypeLists.
template <template <class, class> class C, class... A, class... B>
struct Product<C, TypeList<A...>, TypeList<B...>> {
  /// The row of One: C<One, B> for every B in Bs.
  template <class One>
  using Row = TypeList<C<One, B>...>;
  using type = ConcatT<Row<A>...>;  ///< the rows of every A, one after the other
};
/// Product<C, As, Bs>::type.
template <template <class, class> class C, class As, class Bs>
using ProductT = typename Product<C, As, Bs>::type;

/// std::variant of the types of List.
template <class List>
struct VariantOf;
/// VariantOf of a TypeList.
template <class... Ts>
struct VariantOf<TypeList<Ts...>> {
  using type = std::variant<Ts...>;  ///< std::variant<Ts...>
};

/// The type of List whose Params is P (a compile error names P where there is none).
template <class P, class List>
struct WithParams;
/// First where its Params is P, else the search goes on in Rest.
template <class P, class First, class... Rest>
struct WithParams<P, TypeList<First, Rest...>>
    : std::conditional_t<std::is_same_v<P, typename First::Params>, std::type_identity<First>,
                         WithParams<P, TypeList<Rest...>>> {};

/// std::variant of the Params of every type of List.
template <class List>
struct ParamsVariant;
/// ParamsVariant of a TypeList.
template <class... Ts>
struct ParamsVariant<TypeList<Ts...>> {
  using type = std::variant<typename Ts::Params...>;  ///< std::variant<Ts::Params...>
};

}  // namespace adrcsm
