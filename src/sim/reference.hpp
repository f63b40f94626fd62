// adrcsm simulator: reference signals xd(t) with xd' and xd''.
#pragma once

#include <cmath>
#include <memory>
#include <string>

#include "adrcsm/controller.hpp"

namespace adrcsm::sim {

class ReferenceSignal {
 public:
  virtual ~ReferenceSignal() = default;
  virtual Reference<double> at(double t) const = 0;
};

/// xd = value for t >= time, 0 before; xd' = xd'' = 0 (the step's impulse is not fed
/// forward, as in the paper's step tests).
class StepReference final : public ReferenceSignal {
 public:
  StepReference(double value, double time) : value_(value), time_(time) {}
  Reference<double> at(double t) const override { return {t >= time_ ? value_ : 0.0, 0.0, 0.0}; }

 private:
  double value_, time_;
};

/// xd = offset + amplitude sin(omega t + phase), with its exact derivatives.
class SineReference final : public ReferenceSignal {
 public:
  SineReference(double amplitude, double omega, double phase, double offset)
      : amplitude_(amplitude), omega_(omega), phase_(phase), offset_(offset) {}
  Reference<double> at(double t) const override {
    const double phi = omega_ * t + phase_;
    const double s = std::sin(phi);
    return {offset_ + amplitude_ * s, amplitude_ * omega_ * std::cos(phi),
            -amplitude_ * omega_ * omega_ * s};
  }

 private:
  double amplitude_, omega_, phase_, offset_;
};

/// xd, xd' and xd'' as muParser expressions in t. A derivative left empty is computed
/// from xd by a central difference with step 1e-4 s (error O(1e-8) times xd'''), one-sided
/// for t < 1e-4 s so that a reference defined only for t >= 0 (sqrt(t)) works.
class ExpressionReference final : public ReferenceSignal {
 public:
  /// Throws ExpressionError (paper_plants.hpp) naming "xd", "xd_dot" or "xd_ddot".
  ExpressionReference(const std::string& xd, const std::string& xd_dot, const std::string& xd_ddot);
  ~ExpressionReference() override;
  Reference<double> at(double t) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adrcsm::sim
