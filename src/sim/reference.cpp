#include "reference.hpp"

#include <muParser.h>

#include <cmath>

#include "paper_plants.hpp"

namespace adrcsm::sim {

Reference<double> SineReference::at(double t) const {
  const double phi = omega_ * t + phase_;
  const double s = std::sin(phi);
  return {offset_ + amplitude_ * s, amplitude_ * omega_ * std::cos(phi),
          -amplitude_ * omega_ * omega_ * s};
}

struct ExpressionReference::Impl {
  mutable double t = 0.0;
  mu::Parser xd, xd_dot, xd_ddot;
  bool has_dot = false, has_ddot = false;

  void define(mu::Parser& p, const std::string& which, const std::string& expr) {
    p.DefineVar("t", &t);
    try {
      p.SetExpr(expr);
      p.Eval();
    } catch (const mu::Parser::exception_type& e) {
      throw ExpressionError(which, "expression " + which + " = \"" + expr + "\": " + e.GetMsg() +
                                       " (the only variable is t)");
    }
  }
  double eval(const mu::Parser& p, double at) const {
    t = at;
    return p.Eval();
  }
};

ExpressionReference::ExpressionReference(const std::string& xd, const std::string& xd_dot,
                                         const std::string& xd_ddot)
    : impl_(std::make_unique<Impl>()) {
  impl_->define(impl_->xd, "xd", xd);
  if (!xd_dot.empty()) impl_->define(impl_->xd_dot, "xd_dot", xd_dot), impl_->has_dot = true;
  if (!xd_ddot.empty()) impl_->define(impl_->xd_ddot, "xd_ddot", xd_ddot), impl_->has_ddot = true;
}

ExpressionReference::~ExpressionReference() = default;

Reference<double> ExpressionReference::at(double t) const {
  constexpr double h = 1e-4;
  const Impl& m = *impl_;
  const double x = m.eval(m.xd, t);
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
