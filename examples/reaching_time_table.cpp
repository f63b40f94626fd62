// Prints the closed-form reaching times of every law from the paper's Figure 2 setting
// (s0 = 6, eps = 5; PRL alpha = 0.5; ERL alpha = 0.5, beta = 2, p = 1; SPRL alpha = 0.5,
// delta = 0.5; BRL a = 0.5) and Theorem 1's constant C.
#include <cstdio>

#include "adrcsm/adrcsm.hpp"

namespace {

template <class Law>
void row(const Law& law, double s0) {
  const auto rt = law.reaching_time(s0);
  switch (rt.kind) {
    case adrcsm::ReachKind::kFinite:
      std::printf("| %-4s | %12.9f |\n", Law::kName, rt.seconds);
      break;
    case adrcsm::ReachKind::kAsymptotic:
      std::printf("| %-4s | asymptotic, no finite reaching time |\n", Law::kName);
      break;
    case adrcsm::ReachKind::kNoClosedForm:
      std::printf("| %-4s | finite, no closed form |\n", Law::kName);
      break;
  }
}

}  // namespace

int main() {
  const double s0 = 6.0, eps = 5.0;
  std::printf("Reaching time from s0 = %g with eps = %g (closed forms, seconds)\n\n", s0, eps);
  std::printf("| law  | t_r [s]      |\n|------|--------------|\n");
  row(adrcsm::Crl<double>({.epsilon = eps}), s0);
  row(adrcsm::Prl<double>({.epsilon = eps, .alpha = 0.5}), s0);
  row(adrcsm::Erl<double>({.epsilon = eps, .alpha = 0.5, .beta = 2.0, .p = 1.0}), s0);
  row(adrcsm::Sprl<double>({.epsilon = eps, .alpha = 0.5, .delta = 0.5}), s0);
  row(adrcsm::Dhrl<double>{}, s0);
  row(adrcsm::Brl<double>({.epsilon = eps, .a = 0.5}), s0);
  std::printf("\nTheorem 1 constant C = int_0^pi sin(u)/(sin(u) - u + pi) du = %.12f\n",
              adrcsm::brl_constant());
  std::printf("(the paper states C = 1.0507)\n");
  return 0;
}
