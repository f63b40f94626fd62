// adrcsm scenario files: how deep a scenario may nest.
//
// Every reader of a scenario (the TOML text, a --set key, a MATLAB struct or cell, a Python
// dict) refuses more than kMaxNesting levels before it recurses, so no input can overflow the
// stack of the command, Python or Octave. 64 is Python's limit for nested containers in
// its own parsers' tests and far above any scenario's (the deepest schema path is 4).
#pragma once

#include <cstddef>

namespace adrcsm::scenario {

inline constexpr std::size_t kMaxNesting = 64;

}  // namespace adrcsm::scenario
