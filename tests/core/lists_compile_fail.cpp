// Compiled by the tests core_lists_name_a_bad_law and core_lists_name_a_bad_observer, which
// expect this file NOT to compile and the compiler to name the type that breaks the list: a
// list with a type that is not a ReachingLaw (an Observer with -DADRCSM_BAD_OBSERVER) fails
// at valid_law<NotALaw> (valid_observer<NotAnObserver>), with the requirement it misses:
// both g++ and clang++ then say "[with L = NotALaw]" ("[with O = NotAnObserver]").
#include "adrcsm/observers.hpp"
#include "adrcsm/reaching_laws.hpp"

#ifdef ADRCSM_BAD_OBSERVER
struct NotAnObserver {
  using Scalar = double;
};
static_assert(
    adrcsm::detail::valid_observers(adrcsm::TypeList<adrcsm::Reso<double>, NotAnObserver>{}));
#else
struct NotALaw {
  using Scalar = double;
};
static_assert(adrcsm::detail::valid_laws(adrcsm::TypeList<adrcsm::Crl<double>, NotALaw>{}));
#endif

int main() { return 0; }
