#include "reference.hpp"

#include <cmath>

#include "muparser_support.hpp"

namespace adrcsm::sim {

struct ExpressionReference::Impl {
  mutable double t = 0.0;
  Parameters parameters;
  mu::Parser xd, xd_dot, xd_ddot;
  bool has_dot = false, has_ddot = false;

  void define(mu::Parser& p, const std::string& which, const std::string& expr) {
    p.DefineVar("t", &t);
    detail::define_parameters(p, parameters);
    if (const std::string problem = assignment_problem(expr); !problem.empty())
      throw ExpressionError(which, "expression " + which + " = \"" + expr + "\": " + problem);
    try {
      p.SetExpr(expr);
      p.Eval();
    } catch (const mu::Parser::exception_type& e) {
      throw ExpressionError(
          which, "expression " + which + " = \"" + expr + "\": " + e.GetMsg() +
                     (parameters.empty() ? " (the only variable is t)"
                                         : " (known names: t, pi and the [plant.parameters])"));
    }
  }
  double eval(const mu::Parser& p, double at) const {
    t = at;
    return p.Eval();
  }
};

ExpressionReference::ExpressionReference(const std::string& xd, const std::string& xd_dot,
                                         const std::string& xd_ddot, const Parameters& parameters,
                                         const std::array<const char*, 3>& names)
    : impl_(std::make_unique<Impl>()) {
  impl_->parameters = parameters;
  impl_->define(impl_->xd, names[0], xd);
  if (!xd_dot.empty()) impl_->define(impl_->xd_dot, names[1], xd_dot), impl_->has_dot = true;
  if (!xd_ddot.empty()) impl_->define(impl_->xd_ddot, names[2], xd_ddot), impl_->has_ddot = true;
}

double ExpressionReference::value(double t) const { return impl_->eval(impl_->xd, t); }

double ExpressionReference::rate(double t) const {
  constexpr double h = 1e-4;
  const Impl& m = *impl_;
  if (m.has_dot) return m.eval(m.xd_dot, t);
  if (t < h)
    return (-3 * m.eval(m.xd, t) + 4 * m.eval(m.xd, t + h) - m.eval(m.xd, t + 2 * h)) / (2 * h);
  return (m.eval(m.xd, t + h) - m.eval(m.xd, t - h)) / (2 * h);
}

std::set<std::string> ExpressionReference::used_parameters() const {
  std::set<std::string> used;
  detail::add_used(impl_->xd, impl_->parameters, used);
  if (impl_->has_dot) detail::add_used(impl_->xd_dot, impl_->parameters, used);
  if (impl_->has_ddot) detail::add_used(impl_->xd_ddot, impl_->parameters, used);
  return used;
}

ExpressionReference::~ExpressionReference() = default;

Reference<double> ExpressionReference::at(double t) const {
  constexpr double h = 1e-4;
  const Impl& m = *impl_;
  const double x = m.eval(m.xd, t);
  if (t < h && !(m.has_dot && m.has_ddot)) {
    // Near t = 0 a reference may be undefined for t < 0 (sqrt(t)): one-sided differences.
    // Second-order accurate forward differences, O(h^2) like the central ones.
    const double x1 = m.eval(m.xd, t + h), x2 = m.eval(m.xd, t + 2 * h),
                 x3 = m.eval(m.xd, t + 3 * h);
    Reference<double> r{x, m.has_dot ? m.eval(m.xd_dot, t) : (-3 * x + 4 * x1 - x2) / (2 * h), 0.0};
    r.xd_ddot = m.has_ddot ? m.eval(m.xd_ddot, t) : (2 * x - 5 * x1 + 4 * x2 - x3) / (h * h);
    return r;
  }
  Reference<double> r{x, 0.0, 0.0};
  if (m.has_dot) {
    r.xd_dot = m.eval(m.xd_dot, t);
  } else {
    r.xd_dot = (m.eval(m.xd, t + h) - m.eval(m.xd, t - h)) / (2 * h);
  }
  if (m.has_ddot) {
    r.xd_ddot = m.eval(m.xd_ddot, t);
  } else if (m.has_dot) {
    r.xd_ddot = (m.eval(m.xd_dot, t + h) - m.eval(m.xd_dot, t - h)) / (2 * h);
  } else {
    r.xd_ddot = (m.eval(m.xd, t + h) - 2 * x + m.eval(m.xd, t - h)) / (h * h);
  }
  return r;
}

}  // namespace adrcsm::sim
