// Compiled by the test core_lists_name_a_bad_law, which expects this file NOT to compile and
// the compiler to name the type that breaks the list: a law list with a type that is not a
// ReachingLaw fails at valid_law<NotALaw>, with the requirement it misses.
#include "adrcsm/reaching_laws.hpp"

struct NotALaw {
  using Scalar = double;
};

static_assert(adrcsm::detail::valid_laws(adrcsm::TypeList<adrcsm::Crl<double>, NotALaw>{}));

int main() { return 0; }
