// Every law with Table 1's gains (the paper's 1 kHz comparison; DHRL's and Gao's are the
// project's), in float or double. A law without an entry here does not compile.
#pragma once

#include <tuple>

#include "adrcsm/reaching_laws.hpp"

namespace adrcsm_test {

template <class Law>
Law table1_law() {
  using T = typename Law::Scalar;
  using namespace adrcsm;
  const std::tuple laws{Crl<T>({.epsilon = T(100)}),
                        Prl<T>({.epsilon = T(100), .alpha = T(0.5)}),
                        Erl<T>({.epsilon = T(100), .alpha = T(0.5), .beta = T(2), .p = T(1)}),
                        Sprl<T>({.epsilon = T(100), .alpha = T(0.5), .delta = T(0.5)}),
                        Dhrl<T>({.k1 = T(100), .k2 = T(10), .a = T(1), .b = T(0.1)}),
                        Brl<T>({.epsilon = T(100), .a = T(0.5)}),
                        Gao<T>({.epsilon = T(100), .q = T(10)})};
  return std::get<Law>(laws);
}

}  // namespace adrcsm_test
