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

ChannelSample TwoStatePlant::sample(int, double t, std::span<const double> x,
                                    std::span<const double> u_prev) {
  ChannelSample out;
  out.x1 = out.y = x[0];
  out.x2 = x[1];
  const double gv = g(x[0], x[1], t);
  g_memo_ = {t, x[0], x[1], gv};
  out.x1_dot = out.y_dot = x[1] + gv;
  if (disturbance_wanted()) out.e3 = -(g_dot(x[0], x[1], u_prev[0], t) + h(x[0], x[1], t));
  return out;
}

// RK4 of x1' = x2 + g, x2' = h + b u on a plant of final type P, so that g and h are
// called without virtual dispatch. The first stage reuses g of the last sample when the
// step starts at the sampled state.
template <class P>
void rk4_two_state(const P& p, double t, double h, std::span<double> x, double bu) {
  auto f = [&](double tt, double x1, double x2, double& d1, double& d2) {
    d1 = x2 + p.P::g(x1, x2, tt);
    d2 = p.P::h(x1, x2, tt) + bu;
  };
  double a1, a2, b1, b2, c1, c2, e1, e2;
  const auto& memo = p.g_memo_;
  if (memo.t == t && memo.x1 == x[0] && memo.x2 == x[1]) {
    a1 = x[1] + memo.g;
    a2 = p.P::h(x[0], x[1], t) + bu;
  } else {
    f(t, x[0], x[1], a1, a2);
  }
  f(t + 0.5 * h, x[0] + 0.5 * h * a1, x[1] + 0.5 * h * a2, b1, b2);
  f(t + 0.5 * h, x[0] + 0.5 * h * b1, x[1] + 0.5 * h * b2, c1, c2);
  f(t + h, x[0] + h * c1, x[1] + h * c2, e1, e2);
  x[0] += h / 6.0 * (a1 + 2.0 * b1 + 2.0 * c1 + e1);
  x[1] += h / 6.0 * (a2 + 2.0 * b2 + 2.0 * c2 + e2);
}

void PaperPlant::step(double t, double h, std::span<double> x, std::span<const double> u) const {
  rk4_two_state(*this, t, h, x, b() * u[0]);
}

void ExpressionPlant::step(double t, double h, std::span<double> x,
                           std::span<const double> u) const {
  rk4_two_state(*this, t, h, x, b() * u[0]);
}

double PaperPlant::g(double x1, double, double) const {
  return kind_ == PaperPlantKind::kUnmatched ? std::sin(x1) : 0.0;
}

double PaperPlant::h(double x1, double x2, double) const {
  if (kind_ == PaperPlantKind::kNominal) return std::sin(x1) + x2;
  return 10.0 * std::sin(0.5 * x1) + std::cos(x2);
}

double PaperPlant::g_dot(double x1, double x2, double, double) const {
  // g = sin(x1): g' = cos(x1) x1' = cos(x1) (x2 + sin(x1)).
  return kind_ == PaperPlantKind::kUnmatched ? std::cos(x1) * (x2 + std::sin(x1)) : 0.0;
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
    for (auto& [name, value] : parameters) p.DefineVar(name, &value);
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
    : TwoStatePlant(b, x0), impl_(std::make_unique<Impl>()) {
  impl_->parameters = config.parameters;
  impl_->define(impl_->g, "g", config.g, false);
  impl_->define(impl_->h, "h", config.h, false);
  impl_->g_is_constant = impl_->g.GetUsedVar().empty();
  if (!config.g_dot.empty()) {
    impl_->define(impl_->g_dot, "g_dot", config.g_dot, true);
    impl_->has_g_dot = true;
  }
}

ExpressionPlant::~ExpressionPlant() = default;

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
