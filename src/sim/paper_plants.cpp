#include "paper_plants.hpp"

#include <cmath>
#include <limits>
#include <set>

#include "muparser_support.hpp"

namespace adrcsm::sim {

void TwoStatePlant::derivative(double t, std::span<const double> x, std::span<const double> u,
                               std::span<double> dx) const {
  dx[0] = x[1] + g(x[0], x[1], t);
  dx[1] = h(x[0], x[1], t) + b_ * u[0];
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
    detail::define_parameters(p, parameters);
    if (const std::string problem = assignment_problem(expr); !problem.empty())
      throw ExpressionError(which, "expression " + which + " = \"" + expr + "\": " + problem);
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

std::set<std::string> ExpressionPlant::used_parameters() const {
  std::set<std::string> used;
  detail::add_used(impl_->g, impl_->parameters, used);
  detail::add_used(impl_->h, impl_->parameters, used);
  if (impl_->has_g_dot) detail::add_used(impl_->g_dot, impl_->parameters, used);
  return used;
}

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
