// adrcsm simulator: a plant's [plant.parameters] and the constant expressions over them.
//
// Every numeric key of a plant (b, x0, the joint pair's masses) may be written as an
// expression in the plant's parameters and pi, "K / J", evaluated once when the scenario is
// loaded, that is after its overrides and a sweep's draws: a drawn K changes b.
#pragma once

#include <cstddef>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

namespace adrcsm::sim {

/// The longest [plant.parameters] name muParser takes (its MaxLenIdentifier).
inline constexpr std::size_t kMaxParameterName = 100;

/// What is wrong with `name` as a [plant.parameters] name, or "" when it is usable: muParser
/// takes a letter or '_', then letters, digits or '_', at most kMaxParameterName characters,
/// and the name must not be x1, x2, u, t, pi or one of muParser's functions or constants.
std::string parameter_name_problem(const std::string& name);

/// The allowed form of a [plant.parameters] name, as error messages state it.
std::string parameter_name_form();

/// A user expression that did not parse: which one, where, and why.
struct ExpressionError : std::runtime_error {
  ExpressionError(std::string which_, std::string message)
      : std::runtime_error(message), which(std::move(which_)) {}
  std::string which;
};

/// [plant.parameters]: name -> value.
using Parameters = std::map<std::string, double>;

/// The value of `text`, a muParser expression in the names of `parameters` and the constant
/// pi. Adds the parameters it uses to *used (when given). Throws ExpressionError (which
/// "value") with muParser's message and the names it knows when the text does not parse,
/// uses another name, or has several results.
double evaluate_constant(const std::string& text, const Parameters& parameters,
                         std::set<std::string>* used = nullptr);

/// What is wrong with `text` as an expression of a scenario, "" if nothing: a lone '='
/// (muParser's assignment, which would change a parameter at every evaluation).
std::string assignment_problem(const std::string& text);

/// "B, J, K", or "none": the names of a set as errors list them.
std::string name_list(const std::set<std::string>& names);

}  // namespace adrcsm::sim
