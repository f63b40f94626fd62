// adrcsm scenario files: how deep a scenario may nest.
//
// Every reader of a scenario (the TOML text, a --set key, a MATLAB struct or cell, a Python
// dict) refuses more than kMaxNesting levels before it recurses, so no input can overflow the
// stack of the command, Python or Octave. 64 levels is far above any scenario's: the deepest
// path of the schema, controller[i].observer.type, is 3 tables and an array deep.
#pragma once

#include <cstddef>

namespace adrcsm::scenario {

inline constexpr std::size_t kMaxNesting = 64;

}  // namespace adrcsm::scenario
