// adrcsm scenario files: the one error type of reading and validating them.
#pragma once

#include <stdexcept>

namespace adrcsm::scenario {

/// A scenario that cannot be used: one line, FILE:LINE: KEY: what is wrong; allowed: ...
struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace adrcsm::scenario
