// adrcsm simulator: reference signals xd(t) with xd' and xd''.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <variant>

#include "adrcsm/controller.hpp"
#include "adrcsm/describe.hpp"
#include "data_reference.hpp"
#include "parameters.hpp"

namespace adrcsm::sim {

class ReferenceSignal {
 public:
  virtual ~ReferenceSignal() = default;
  virtual Reference<double> at(double t) const = 0;
};

/// The parameters of each reference signal; a scenario names the signal by its key.
struct StepParams {
  double value = 1.0;  ///< xd after the step
  double time = 0.0;   ///< [s], [0, inf)
};
struct SineParams {
  double amplitude = 1.0, omega = 1.0, phase = 0.0, offset = 0.0;
};
/// xd, xd', xd'' as expressions in t; empty derivatives are differenced.
struct ExpressionReferenceParams {
  std::string xd, xd_dot, xd_ddot;
};

}  // namespace adrcsm::sim

namespace adrcsm {
template <>
struct Describe<sim::StepParams>
    : Names<"step", "step", "xd = value for t >= time, 0 before; xd' = xd'' = 0"> {
  using P = sim::StepParams;  ///< the described struct
  static constexpr auto kFields =
      std::tuple{number_field("value", &P::value, Domain::kFinite, "", "xd after the step"),
                 number_field("time", &P::time, Domain::kNonNegative, "s", "time of the step")};
};
template <>
struct Describe<sim::SineParams>
    : Names<"sine", "sine", "xd = offset + amplitude sin(omega t + phase)"> {
  using P = sim::SineParams;  ///< the described struct
  static constexpr auto kFields =
      std::tuple{number_field("amplitude", &P::amplitude, Domain::kFinite, "", "amplitude"),
                 number_field("omega", &P::omega, Domain::kFinite, "rad/s", "angular frequency"),
                 number_field("phase", &P::phase, Domain::kFinite, "rad", "phase"),
                 number_field("offset", &P::offset, Domain::kFinite, "", "offset")};
};
template <>
struct Describe<sim::ExpressionReferenceParams>
    : Names<"expression", "expression",
            "xd (required), xd_dot, xd_ddot: expressions in t; a missing derivative is a central "
            "difference with step 1e-4 s (one-sided for t < 1e-4 s)"> {
  static constexpr std::tuple<> kFields{};  // strings: read by the scenario reader
};
}  // namespace adrcsm

namespace adrcsm::sim {

/// xd = value for t >= time, 0 before; xd' = xd'' = 0 (the step's impulse is not fed
/// forward, as in the paper's step tests).
class StepReference final : public ReferenceSignal {
 public:
  using Params = StepParams;
  StepReference(double value, double time) : value_(value), time_(time) {}
  explicit StepReference(const StepParams& p) : StepReference(p.value, p.time) {}
  Reference<double> at(double t) const override { return {t >= time_ ? value_ : 0.0, 0.0, 0.0}; }

 private:
  double value_, time_;
};

/// xd = offset + amplitude sin(omega t + phase), with its exact derivatives.
class SineReference final : public ReferenceSignal {
 public:
  using Params = SineParams;
  SineReference(double amplitude, double omega, double phase, double offset)
      : amplitude_(amplitude), omega_(omega), phase_(phase), offset_(offset) {}
  explicit SineReference(const SineParams& p)
      : SineReference(p.amplitude, p.omega, p.phase, p.offset) {}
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
  using Params = ExpressionReferenceParams;
  /// Throws ExpressionError (parameters.hpp) naming "xd", "xd_dot" or "xd_ddot" (or the
  /// three `names` given: the same signal serves the disturbances, [disturbance] input).
  /// The expressions may use pi and the names of `parameters`.
  ExpressionReference(const std::string& xd, const std::string& xd_dot, const std::string& xd_ddot,
                      const Parameters& parameters = {},
                      const std::array<const char*, 3>& names = {"xd", "xd_dot", "xd_ddot"});
  explicit ExpressionReference(const ExpressionReferenceParams& p)
      : ExpressionReference(p.xd, p.xd_dot, p.xd_ddot) {}
  ~ExpressionReference() override;
  Reference<double> at(double t) const override;
  /// xd alone, and xd' alone (as at() computes them): one evaluation, or the two or three
  /// of the difference, where at() makes up to seven.
  double value(double t) const;
  double rate(double t) const;
  /// The names of `parameters` the expressions use.
  std::set<std::string> used_parameters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The reference of a CSV time series (DataReferenceParams). xd is linear between the rows
/// and held at the first row's value before it and the last's after it. With the prefilter
/// the reference is x of (d/dt + w)^3 x = w^3 xd, at rest at xd(t_0) until t_0, with x' and
/// x'' its exact derivatives: on a row's segment the input is a ramp a + m tau, whose
/// particular solution is x = a + m (tau - 3 / w) (the lag 3 / w), and the rest decays by
/// exp(A tau) = exp(-w tau) (I + tau K + tau^2 K^2 / 2), K = A + w I nilpotent: exact, with
/// no integration step (docs/maths.md). With the columns, xd, xd' and xd'' are each linear
/// between the rows.
class DataReference final : public ReferenceSignal {
 public:
  using Params = DataReferenceParams;
  /// The reference of p.data (not null), filtered or with its columns as p says.
  explicit DataReference(const DataReferenceParams& p);
  Reference<double> at(double t) const override;

 private:
  DataReferenceParams p_;  // with its states, computed here if the scenario has not
};

/// Every reference signal, in the order the docs list them.
using AllReferences = TypeList<StepReference, SineReference, ExpressionReference, DataReference>;
using ReferenceConfig =
    std::variant<StepParams, SineParams, ExpressionReferenceParams, DataReferenceParams>;

}  // namespace adrcsm::sim
