// adrcsm: descriptors of parameter structs, the one place that names their fields.
//
// Every parameter struct P of a law, an observer or the controller has a specialisation
// `Describe<P>` (beside P), on the base Names<kKey, kOwner, kDoc>, with
//
//   kKey     the name a scenario file and the command use ("brl"; "" where none)
//   kOwner   the name errors use ("BRL")
//   kDoc     one line for the documentation tables: the law's equation, say
//   kFields  a tuple of number_field(...) and choice_field(...) entries, in the order
//            validate() checks them (the simulator's plants also use array_field,
//            list_field and text_field: x0, a matrix, an expression)
//
// From that table come validate() (domains), the scenario reader, the command's flags and
// the scenario documentation, so a field is declared once. The default of a field is its
// struct's default member initialiser. Standard library only; nothing here allocates.
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "params.hpp"
#include "type_list.hpp"

namespace adrcsm {

/// The set of values a number field accepts.
enum class Domain {
  kAny,               ///< any number but NaN
  kFinite,            ///< (-inf, inf): finite
  kPositive,          ///< (0, inf)
  kPositiveOrInf,     ///< (0, inf]
  kNonNegative,       ///< [0, inf)
  kNonNegativeOrInf,  ///< [0, inf]
  kOpenUnit,          ///< (0, 1)
  kNonZero,           ///< finite and nonzero
  kWholeNumber,       ///< an integer in [0, 2^53], each of which a double holds exactly
  kZeroOrNormal,      ///< 0 or a finite normal number: no subnormal (|x| < the type's min())
};

/// The allowed range as errors and documentation write it.
[[nodiscard]] constexpr const char* domain_text(Domain d) noexcept {
  switch (d) {
    case Domain::kAny:
      return "any number";
    case Domain::kFinite:
      return "(-inf, inf), finite";
    case Domain::kPositive:
      return "(0, inf)";
    case Domain::kPositiveOrInf:
      return "(0, inf]";
    case Domain::kNonNegative:
      return "[0, inf)";
    case Domain::kNonNegativeOrInf:
      return "[0, inf]";
    case Domain::kOpenUnit:
      return "(0, 1)";
    case Domain::kNonZero:
      return "finite and nonzero";
    case Domain::kWholeNumber:
      return "integer in [0, 9007199254740992]";
    case Domain::kZeroOrNormal:  // the bound of double, which every reader uses
      return "0 or a finite normal number, |x| >= 2.2250738585072014e-308 (subnormals are "
             "rejected)";
  }
  return "";
}

/// Whether v lies in d. NaN lies in none.
template <std::floating_point T>
[[nodiscard]] bool in_domain(T v, Domain d) noexcept {
  switch (d) {
    case Domain::kAny:
      return !std::isnan(v);
    case Domain::kFinite:
      return std::isfinite(v);
    case Domain::kPositive:
      return std::isfinite(v) && v > T(0);
    case Domain::kPositiveOrInf:
      return !std::isnan(v) && v > T(0);
    case Domain::kNonNegative:
      return std::isfinite(v) && v >= T(0);
    case Domain::kNonNegativeOrInf:
      return !std::isnan(v) && v >= T(0);
    case Domain::kOpenUnit:
      return std::isfinite(v) && v > T(0) && v < T(1);
    case Domain::kNonZero:
      return std::isfinite(v) && v != T(0);
    case Domain::kWholeNumber:
      return std::isfinite(v) && v >= T(0) && v <= T(9007199254740992.0) && std::floor(v) == v;
    case Domain::kZeroOrNormal:
      return v == T(0) || (std::isfinite(v) && std::abs(v) >= std::numeric_limits<T>::min());
  }
  return false;
}

/// A floating-point field of P.
template <class P, std::floating_point T>
struct NumberField {
  using Params = P;  ///< the parameter struct the field belongs to
  using Value = T;   ///< the field's type
  const char* name;  ///< key in files and flags, equal to the member's name
  T P::*member;      ///< the member of P that holds the value
  Domain domain;     ///< the values the field accepts
  const char* unit;  ///< e.g. "1/s"; "" for a pure number
  const char* doc;   ///< one line: what the field means
  bool required;     ///< a scenario file must give it (it has no useful default)
};

/// One allowed text of a choice field and the value it stands for.
template <class E>
struct Choice {
  const char* text;  ///< the text in files and flags, e.g. "zoh"
  E value;           ///< the value it stands for
};

/// An enumeration field of P, given in files and flags as one of its choices' texts.
template <class P, class E, std::size_t N>
struct ChoiceField {
  using Params = P;                  ///< the parameter struct the field belongs to
  using Value = E;                   ///< the field's enumeration type
  const char* name;                  ///< key in files and flags, equal to the member's name
  E P::*member;                      ///< the member of P that holds the value
  std::array<Choice<E>, N> choices;  ///< every allowed text and its value
  const char* doc;                   ///< one line: what the field means

  /// The text of value e ("" if it has none).
  [[nodiscard]] constexpr const char* text_of(E e) const noexcept {
    for (const auto& c : choices)
      if (c.value == e) return c.text;
    return "";
  }
  /// The choice with this text, or nullptr.
  [[nodiscard]] constexpr const Choice<E>* find(std::string_view text) const noexcept {
    for (const auto& c : choices)
      if (text == c.text) return &c;
    return nullptr;
  }
};

/// A fixed-size array of numbers of P, each element in one domain (a plant's x0, say).
template <class P, std::floating_point T, std::size_t N>
struct ArrayField {
  using Params = P;                        ///< the parameter struct the field belongs to
  using Value = T;                         ///< the type of an element
  static constexpr std::size_t kSize = N;  ///< the number of elements
  const char* name;                        ///< key in files, equal to the member's name
  std::array<T, N> P::*member;             ///< the member of P that holds the values
  Domain domain;                           ///< the values every element accepts
  const char* unit;                        ///< e.g. "rad"; "" for a pure number
  const char* doc;                         ///< one line: what the field means
};

/// A list of finite numbers of P whose length the file sets, at most max_size: a vector
/// (S = std::vector<double>) or a matrix of max_size rows of at most max_size numbers each
/// (S = std::vector<std::vector<double>>). The simulator's plants of order n use it; the
/// core's own structs have none.
template <class P, class S>
struct ListField {
  using Params = P;      ///< the parameter struct the field belongs to
  const char* name;      ///< key in files, equal to the member's name
  S P::*member;          ///< the member of P that holds the numbers
  std::size_t max_size;  ///< the most entries (of a vector) or rows and columns (a matrix)
  bool required;         ///< a scenario file must give it; else the member's default stays
  const char* doc;       ///< one line: what the field means
};

/// A text of P (an expression, say), held in a member of type S (std::string where the
/// struct may allocate; the core's own structs have none).
template <class P, class S>
struct TextField {
  using Params = P;  ///< the parameter struct the field belongs to
  const char* name;  ///< key in files, equal to the member's name
  S P::*member;      ///< the member of P that holds the text
  bool required;     ///< a scenario file must give it; else the member's default stays
  const char* doc;   ///< one line: what the field means
};

/// The NumberField of `member`, key `name`, in `domain`, measured in `unit` ("" for a pure
/// number), described by `doc`; `required`: a scenario file must give it.
template <class P, std::floating_point T>
constexpr NumberField<P, T> number_field(const char* name, T P::*member, Domain domain,
                                         const char* unit, const char* doc,
                                         bool required = false) noexcept {
  return {name, member, domain, unit, doc, required};
}

/// The ChoiceField of `member`, key `name`, with the allowed texts and values `choices`,
/// described by `doc`.
template <class P, class E, std::size_t N>
constexpr ChoiceField<P, E, N> choice_field(const char* name, E P::*member,
                                            const std::type_identity_t<Choice<E>> (&choices)[N],
                                            const char* doc) noexcept {
  std::array<Choice<E>, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = choices[i];
  return {name, member, a, doc};
}

/// The ArrayField of `member`, key `name`, every element in `domain`, measured in `unit`.
template <class P, std::floating_point T, std::size_t N>
constexpr ArrayField<P, T, N> array_field(const char* name, std::array<T, N> P::*member,
                                          Domain domain, const char* unit,
                                          const char* doc) noexcept {
  return {name, member, domain, unit, doc};
}

/// The ListField of `member`, key `name`, at most max_size entries (or rows and columns).
template <class P, class S>
constexpr ListField<P, S> list_field(const char* name, S P::*member, std::size_t max_size,
                                     bool required, const char* doc) noexcept {
  return {name, member, max_size, required, doc};
}

/// The TextField of `member`, key `name`; `required`: a scenario file must give it.
template <class P, class S>
constexpr TextField<P, S> text_field(const char* name, S P::*member, bool required,
                                     const char* doc) noexcept {
  return {name, member, required, doc};
}

/// A string literal as a template argument: Names<"brl", "BRL", "...">.
template <std::size_t N>
struct Text {
  char value[N];  ///< the characters and the terminating NUL
  /// The literal's characters.
  constexpr Text(const char (&s)[N]) noexcept {  // NOLINT: implicit, as a literal converts
    for (std::size_t i = 0; i < N; ++i) value[i] = s[i];
  }
};

/// The three names of a descriptor, as a base of Describe<P>: kKey, the name scenario
/// files and the command use ("" for none); kOwner, the name errors use; kDoc, one line for
/// the documentation tables.
template <Text Key, Text Owner, Text Doc>
struct Names {
  static constexpr const char* kKey = Key.value;      ///< the name files and flags use
  static constexpr const char* kOwner = Owner.value;  ///< the name errors use
  static constexpr const char* kDoc = Doc.value;      ///< one line for the documentation
};

/// Specialised beside each parameter struct; the primary template is never defined, so a
/// struct without a descriptor fails to compile wherever one is needed.
template <class P>
struct Describe;

/// Whether F is a NumberField (false for a ChoiceField).
template <class F>
inline constexpr bool kIsNumberField = false;
/// True: F is a NumberField.
template <class P, class T>
inline constexpr bool kIsNumberField<NumberField<P, T>> = true;

/// Whether F is an ArrayField.
template <class F>
inline constexpr bool kIsArrayField = false;
/// True: F is an ArrayField.
template <class P, class T, std::size_t N>
inline constexpr bool kIsArrayField<ArrayField<P, T, N>> = true;
/// Whether F is a ListField.
template <class F>
inline constexpr bool kIsListField = false;
/// True: F is a ListField.
template <class P, class S>
inline constexpr bool kIsListField<ListField<P, S>> = true;
/// Whether F is a TextField.
template <class F>
inline constexpr bool kIsTextField = false;
/// True: F is a TextField.
template <class P, class S>
inline constexpr bool kIsTextField<TextField<P, S>> = true;

/// A parameter struct with a descriptor: Describe<P> has kKey, kOwner, kDoc and kFields.
template <class P>
concept Described = requires {
  { Describe<P>::kKey } -> std::convertible_to<const char*>;
  { Describe<P>::kOwner } -> std::convertible_to<const char*>;
  { Describe<P>::kDoc } -> std::convertible_to<const char*>;
  Describe<P>::kFields;
};

/// Calls f(field) for every field of P's descriptor, in order.
template <Described P, class F>
constexpr void for_each_field(F&& f) {
  std::apply([&](const auto&... field) { (f(field), ...); }, Describe<P>::kFields);
}

/// The first number (or array element) of p outside its field's domain, or an empty error.
template <Described P>
[[nodiscard]] ParamError validate_fields(const P& p) noexcept {
  ParamError out{};
  for_each_field<P>([&](const auto& f) {
    using F = std::decay_t<decltype(f)>;
    auto check = [&](auto v, Domain d) {
      if (!out && !in_domain(v, d))
        out = {Describe<P>::kOwner, f.name, static_cast<double>(v), domain_text(d)};
    };
    if constexpr (kIsNumberField<F>) check(p.*(f.member), f.domain);
    if constexpr (kIsArrayField<F>)
      for (const auto v : p.*(f.member)) check(v, f.domain);
  });
  return out;
}

namespace detail {
constexpr bool same_text(const char* a, const char* b) noexcept {
  return std::string_view(a) == std::string_view(b);
}
}  // namespace detail

/// Calls f(std::type_identity<T>{}) for the type T of List whose Params' key is `key`;
/// returns whether there was one.
template <class List, class F>
constexpr bool with_key(std::string_view key, List list, F&& f) {
  return with_first_type(
      list,
      [&]<class T>(std::type_identity<T>) { return key == Describe<typename T::Params>::kKey; },
      std::forward<F>(f));
}

/// Whether the keys of the parameter structs Ps are all different.
template <class... Ps>
constexpr bool keys_unique() noexcept {
  const std::array<const char*, sizeof...(Ps)> keys{Describe<Ps>::kKey...};
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (std::size_t j = i + 1; j < keys.size(); ++j)
      if (detail::same_text(keys[i], keys[j])) return false;
  return true;
}

}  // namespace adrcsm
