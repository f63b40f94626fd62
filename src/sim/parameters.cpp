// adrcsm simulator: [plant.parameters] names, and the constant expressions over them
// (parameters.hpp).
#include "parameters.hpp"

#include <set>

#include "muparser_support.hpp"

namespace adrcsm::sim {
namespace {

// The names a default muParser parser already knows: its functions and constants.
const std::set<std::string>& builtin_names() {
  static const std::set<std::string> names = [] {
    std::set<std::string> out;
    const mu::Parser p;
    for (const auto& [name, fun] : p.GetFunDef()) out.insert(name);
    for (const auto& [name, value] : p.GetConst()) out.insert(name);
    return out;
  }();
  return names;
}

std::string builtin_list() {
  std::string out;
  for (const auto& n : builtin_names()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::string parameter_name_form() {
  return "a letter or '_', then letters, digits or '_', at most " +
         std::to_string(kMaxParameterName) +
         " characters; not x1, x2, u, t, pi or a muParser function or constant (" + builtin_list() +
         ")";
}

std::string parameter_name_problem(const std::string& name) {
  auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (name.empty()) return "an empty name";
  if (name.size() > kMaxParameterName)
    return "a name of " + std::to_string(name.size()) + " characters, longer than " +
           std::to_string(kMaxParameterName);
  if (!letter(name[0])) return "a name that does not start with a letter or '_'";
  for (const char c : name)
    if (!letter(c) && !digit(c)) return "a name with a character other than letters, digits, '_'";
  static const std::set<std::string> taken{"x1", "x2", "u", "t"};
  if (taken.count(name)) return "a variable of the expressions";
  if (name == "pi") return "the constant pi of the expressions";
  if (builtin_names().count(name)) return "a muParser function or constant";
  return "";
}

std::string assignment_problem(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '=' && (i == 0 || std::string("=<>!").find(text[i - 1]) == std::string::npos) &&
        (i + 1 == text.size() || text[i + 1] != '='))
      return "a lone '=' assigns; write the value's expression alone (== compares)";
  return "";
}

std::string name_list(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

double evaluate_constant(const std::string& text, const Parameters& parameters,
                         std::set<std::string>* used) {
  Parameters values = parameters;  // the parser binds to its own copy
  // muParser's assignment (K = 3) would set the parser's copy and return the value.
  if (const std::string problem = assignment_problem(text); !problem.empty())
    throw ExpressionError("value", "\"" + text + "\": " + problem);
  mu::Parser p;
  detail::define_parameters(p, values);
  try {
    p.SetExpr(text);
    int results = 0;
    p.Eval(results);
    if (results != 1)
      throw ExpressionError("value", "\"" + text + "\" has " + std::to_string(results) +
                                         " results (a comma); expected one value");
    if (used) detail::add_used(p, values, *used);
    return p.Eval();
  } catch (const mu::Parser::exception_type& e) {
    std::set<std::string> names;
    for (const auto& [name, value] : parameters) names.insert(name);
    throw ExpressionError(
        "value", "\"" + text + "\": " + e.GetMsg() +
                     " (known names: pi and the [plant.parameters]: " + name_list(names) + ")");
  }
}

}  // namespace adrcsm::sim
