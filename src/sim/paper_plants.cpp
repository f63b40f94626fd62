#include "paper_plants.hpp"

#include <muParser.h>

#include <cmath>
#include <limits>
#include <set>

namespace adrcsm::sim {

void TwoStatePlant::derivative(double t, std::span<const double> x, std::span<const double> u,
                               std::span<double> dx) const {
  dx[0] = x[1] + g(x[0], x[1], t);
  dx[1] = h(x[0], x[1], t) + b_ * u[0];
}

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
         " characters; not x1, x2, u, t or a muParser function or constant (" + builtin_list() +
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
  if (builtin_names().count(name)) return "a muParser function or constant";
  return "";
}

// ---------------------------------------------------------------------------------------
struct ExpressionPlant::Impl {
  mutable double x1 = 0, x2 = 0, u = 0, t = 0;
  std::map<std::string, double> parameters;
  mu::Parser g, h, g_dot;
  bool has_g_dot = false;
  bool g_is_constant = false;

  void define(mu::Parser& p, const std::string& which, const std::string& expr, bool allow_u) {
    p.DefineVar("x1", &x1);
    p.DefineVar("x2", &x2);
    p.DefineVar("t", &t);
    if (allow_u) p.DefineVar("u", &u);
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
    try {
      p.SetExpr(expr);
      p.Eval();  // parses; an unknown name is reported here
    } catch (const mu::Parser::exception_type& e) {
      std::string msg = "expression " + which + " = \"" + expr + "\": " + e.GetMsg();
      const std::string token = e.GetToken();
      if (!allow_u && token == "u")
        msg += " (u may not appear in " + which + ": it enters only through b*u in x2')";
      else if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN)
        msg += " (known names: x1, x2, t" + std::string(allow_u ? ", u" : "") +
               (parameters.empty() ? "" : ", and the [plant.parameters] names") + ")";
      throw ExpressionError(which, msg);
    }
  }
};

ExpressionPlant::ExpressionPlant(const ExpressionPlantConfig& config, double b,
                                 std::array<double, 2> x0)
    : TwoStatePlantOf(b, x0), impl_(std::make_unique<Impl>()) {
  impl_->parameters = config.parameters;
  try {
    impl_->define(impl_->g, "g", config.g, false);
    impl_->define(impl_->h, "h", config.h, false);
    impl_->g_is_constant = impl_->g.GetUsedVar().empty();
    if (!config.g_dot.empty()) {
      impl_->define(impl_->g_dot, "g_dot", config.g_dot, true);
      impl_->has_g_dot = true;
    }
  } catch (const mu::Parser::exception_type& e) {  // anything define() did not catch
    throw ExpressionError("expression", "muParser: " + e.GetMsg());
  }
}

ExpressionPlant::~ExpressionPlant() = default;

bool ExpressionPlant::knows_e3() const { return impl_->has_g_dot || impl_->g_is_constant; }

double ExpressionPlant::g(double x1, double x2, double t) const {
  impl_->x1 = x1, impl_->x2 = x2, impl_->t = t;
  return impl_->g.Eval();
}

double ExpressionPlant::h(double x1, double x2, double t) const {
  impl_->x1 = x1, impl_->x2 = x2, impl_->t = t;
  return impl_->h.Eval();
}

double ExpressionPlant::g_dot(double x1, double x2, double u, double t) const {
  if (impl_->has_g_dot) {
    impl_->x1 = x1, impl_->x2 = x2, impl_->u = u, impl_->t = t;
    return impl_->g_dot.Eval();
  }
  return impl_->g_is_constant ? 0.0 : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace adrcsm::sim
