// adrcsm simulator: what every muParser expression of a scenario shares (internal to
// adrcsm_sim): the constant pi, the [plant.parameters] as variables, and which of them an
// expression uses.
#pragma once

#include <muParser.h>

#include <numbers>
#include <set>
#include <string>

#include "parameters.hpp"

namespace adrcsm::sim::detail {

/// Defines pi and every parameter (bound to its entry of `parameters`, which must outlive
/// the parser). Throws ExpressionError ("parameters") for a name muParser refuses.
inline void define_parameters(mu::Parser& p, Parameters& parameters) {
  p.DefineConst("pi", std::numbers::pi);
  for (auto& [name, value] : parameters) {
    try {
      p.DefineVar(name, &value);
    } catch (const mu::Parser::exception_type& e) {
      // The scenario reader rejects such names first; this keeps any other caller safe
      // (mu::ParserError is not a std::exception and would end the program).
      throw ExpressionError("parameters", "parameter name \"" + name + "\": " + e.GetMsg() +
                                              "; allowed: " + parameter_name_form());
    }
  }
}

/// Adds to *used the names of `parameters` that the parsed expression of p uses.
inline void add_used(const mu::Parser& p, const Parameters& parameters,
                     std::set<std::string>& used) {
  for (const auto& [name, ptr] : p.GetUsedVar())
    if (parameters.count(name)) used.insert(name);
}

}  // namespace adrcsm::sim::detail
