// Every law with Table 1's gains (the paper's 1 kHz comparison), in float or double: the
// law's first number field, its gain (epsilon, or DHRL's k1), is 100 and the others keep their
// defaults; DHRL's k2 and b, which Table 1 does not give, are the project's. A new law takes
// the rule without an edit here.
#pragma once

#include <tuple>

#include "adrcsm/reaching_laws.hpp"

namespace adrcsm_test {

template <class Law>
Law table1_law() {
  using T = typename Law::Scalar;
  using P = typename Law::Params;
  P p{};
  bool first = true;  // the first number field: a law's gain comes first in its descriptor
  adrcsm::for_each_field<P>([&](const auto& f) {
    if constexpr (adrcsm::kIsNumberField<std::decay_t<decltype(f)>>) {
      if (first) p.*(f.member) = T(100);
      first = false;
    }
  });
  if constexpr (std::is_same_v<P, adrcsm::DhrlParams<T>>) {
    p.k2 = T(10);
    p.b = T(0.1);
  }
  return Law(p);
}

}  // namespace adrcsm_test
