// adrcsm scenario files: the one error type of reading and validating them.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace adrcsm::scenario {

/// A scenario that cannot be used: one line, FILE:LINE: KEY: what is wrong; allowed: ...
/// One error a line when a file has several.
struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
  ScenarioError(const std::string& what, std::vector<std::string> unknown)
      : std::runtime_error(what), unknown_keys(std::move(unknown)) {}
  /// The keys among the errors that name no key of the schema (unknown key, no such
  /// controller): a sweep refuses those before any run, whatever the value.
  std::vector<std::string> unknown_keys;
};

}  // namespace adrcsm::scenario
