// adrcsm simulator: the plants of the paper's section 4.1 and a user-defined one.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "adrcsm/describe.hpp"
#include "parameters.hpp"
#include "plant.hpp"
#include "rk4.hpp"

namespace adrcsm::sim {

/// A single-channel plant x1' = x2 + g(x1, x2, t), x2' = h(x1, x2, t) + b u, described by
/// g, its total derivative g' (which may depend on u through x2') and h.
class TwoStatePlant : public Plant {
 public:
  static constexpr int kChannels = 1;
  static constexpr std::size_t kStateSize = 2;
  TwoStatePlant(double b, std::array<double, 2> x0) : b_(b), x0_(x0) {}
  int channels() const override { return 1; }
  std::string channel_name(int) const override { return ""; }
  std::size_t state_size() const override { return 2; }
  std::vector<double> initial_state() const override { return {x0_[0], x0_[1]}; }
  void derivative(double t, std::span<const double> x, std::span<const double> u,
                  std::span<double> dx) const override;
  ChannelSample sample(int, double t, std::span<const double> x,
                       std::span<const double> u_prev) override {
    return sample_as(*this, t, x, u_prev);
  }
  void step(double t, double h, std::span<double> x, std::span<const double> u) const override {
    step_as(*this, t, h, x, u);
  }
  double b() const { return b_; }
  double nominal_b(int) const override { return b_; }

  virtual double g(double x1, double x2, double t) const = 0;
  virtual double h(double x1, double x2, double t) const = 0;
  /// g' along the trajectory with input u; NaN where the plant does not know it.
  virtual double g_dot(double x1, double x2, double u, double t) const = 0;

 protected:
  // sample() and step() written once for any plant type P: a final P calls its g, h and
  // g' without virtual dispatch (P is final), so the simulator's loop can inline them.
  template <class P>
  ChannelSample sample_as(const P& p, double t, std::span<const double> x,
                          std::span<const double> u_prev) const {
    ChannelSample out;
    out.x1 = out.y = x[0];
    out.x2 = x[1];
    const double gv = p.g(x[0], x[1], t);
    memo_ = {t, x[0], x[1], gv};
    out.x1_dot = out.y_dot = x[1] + gv;
    if (disturbance_wanted()) out.e3 = -(p.g_dot(x[0], x[1], u_prev[0], t) + p.h(x[0], x[1], t));
    return out;
  }
  // Classic RK4 with u held; the first stage reuses g of the last sample when the step
  // starts at the sampled state.
  template <class P>
  void step_as(const P& p, double t, double h, std::span<double> x,
               std::span<const double> u) const {
    const double bu = b_ * u[0];
    using V = std::array<double, 2>;
    auto f = [&](double tt, const auto& y, V& dy) {
      dy[0] = y[1] + p.g(y[0], y[1], tt);
      dy[1] = p.h(y[0], y[1], tt) + bu;
    };
    V k[4], tmp;
    const bool memo = memo_.t == t && memo_.x1 == x[0] && memo_.x2 == x[1];
    if (memo) k[0] = {x[1] + memo_.g, p.h(x[0], x[1], t) + bu};
    rk4_step(f, t, h, 2, x, k, tmp, memo);
  }

 private:
  struct GMemo {
    double t = std::numeric_limits<double>::quiet_NaN(), x1 = 0.0, x2 = 0.0, g = 0.0;
  };
  mutable GMemo memo_;
  double b_;
  std::array<double, 2> x0_;
};

/// A final two-state plant P: sample() and step() call P's g, h and g' directly, so the
/// simulator's loop can inline them.
template <class P>
class TwoStatePlantOf : public TwoStatePlant {
 public:
  using TwoStatePlant::TwoStatePlant;
  ChannelSample sample(int, double t, std::span<const double> x,
                       std::span<const double> u_prev) override {
    return sample_as(static_cast<const P&>(*this), t, x, u_prev);
  }
  void step(double t, double h, std::span<double> x, std::span<const double> u) const override {
    step_as(static_cast<const P&>(*this), t, h, x, u);
  }
  /// P* when PlantRef lists P, Plant* otherwise (the variant picks the exact match).
  PlantRef ref() override { return static_cast<P*>(this); }
};

/// The paper's plants (b = 1, x(0) = 0 in the paper):
///   nominal   x1' = x2,            x2' = sin(x1) + x2 + b u                    (eq. 57)
///   matched   x1' = x2,            x2' = 10 sin(0.5 x1) + cos(x2) + b u        (eq. 58)
///   unmatched x1' = x2 + sin(x1),  x2' = 10 sin(0.5 x1) + cos(x2) + b u        (eq. 59)
enum class PaperPlantKind { kNominal, kMatched, kUnmatched };

/// The keys of a paper plant of kind K ("paper-nominal" and so on).
template <PaperPlantKind K>
struct PaperPlantParams {
  double b = 1.0;                      ///< input gain of x2' = h + b u, nonzero
  std::array<double, 2> x0{0.0, 0.0};  ///< initial state (x1, x2)
};

class PaperPlant final : public TwoStatePlantOf<PaperPlant> {
 public:
  PaperPlant(PaperPlantKind kind, double b, std::array<double, 2> x0)
      : TwoStatePlantOf(b, x0), kind_(kind) {}
  template <PaperPlantKind K>
  explicit PaperPlant(const PaperPlantParams<K>& p) : PaperPlant(K, p.b, p.x0) {}
  double g(double x1, double, double) const override {
    return kind_ == PaperPlantKind::kUnmatched ? std::sin(x1) : 0.0;
  }
  double h(double x1, double x2, double) const override {
    if (kind_ == PaperPlantKind::kNominal) return std::sin(x1) + x2;
    return 10.0 * std::sin(0.5 * x1) + std::cos(x2);
  }
  /// g = sin(x1): g' = cos(x1) x1' = cos(x1) (x2 + sin(x1)).
  double g_dot(double x1, double x2, double, double) const override {
    return kind_ == PaperPlantKind::kUnmatched ? std::cos(x1) * (x2 + std::sin(x1)) : 0.0;
  }

 private:
  PaperPlantKind kind_;
};

/// g, h and optionally g' given as muParser expressions in x1, x2, u, t and the names of
/// `parameters`. h must not use u (u enters through b u). Without a g' expression, g' is
/// known only when g is a constant; otherwise e3 is unknown (NaN).
struct ExpressionPlantConfig {
  std::string g = "0";
  std::string h = "0";
  std::string g_dot;  ///< empty: not given
  std::map<std::string, double> parameters;
};

/// The keys of model "expression": g, h, g_dot (with the [plant.parameters] bound by
/// ExpressionPlant::bind), b and x0.
struct ExpressionPlantParams : ExpressionPlantConfig {
  double b = 1.0;                      ///< input gain of x2' = h + b u, nonzero
  std::array<double, 2> x0{0.0, 0.0};  ///< initial state (x1, x2)
};

class ExpressionPlant final : public TwoStatePlantOf<ExpressionPlant> {
 public:
  using Params = ExpressionPlantParams;  ///< its scenario keys
  explicit ExpressionPlant(const Params& p) : ExpressionPlant(p, p.b, p.x0) {}
  /// p.parameters = parameters; the names of them that g, h and g_dot use. Throws
  /// ExpressionError naming the expression that does not compile.
  static std::set<std::string> bind(Params& p, const Parameters& parameters) {
    p.parameters = parameters;
    return ExpressionPlant(p).used_parameters();
  }
  /// Throws ExpressionError naming the expression ("g", "h", "g_dot"), the position and
  /// the offending token when one does not parse or uses an unknown name.
  ExpressionPlant(const ExpressionPlantConfig& config, double b, std::array<double, 2> x0);
  ~ExpressionPlant() override;
  double g(double x1, double x2, double t) const override;
  double h(double x1, double x2, double t) const override;
  double g_dot(double x1, double x2, double u, double t) const override;
  /// e3 needs g': known when g_dot is given or g is a constant.
  bool knows_e3() const override;
  /// The [plant.parameters] names that g, h or g_dot use.
  std::set<std::string> used_parameters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adrcsm::sim

namespace adrcsm {

/// The keys of model "paper-nominal", "paper-matched" or "paper-unmatched".
template <sim::PaperPlantKind K>
struct Describe<sim::PaperPlantParams<K>> {
  using P = sim::PaperPlantParams<K>;  ///< the described struct
  /// The value of model.
  static constexpr const char* kKey = K == sim::PaperPlantKind::kNominal   ? "paper-nominal"
                                      : K == sim::PaperPlantKind::kMatched ? "paper-matched"
                                                                           : "paper-unmatched";
  static constexpr const char* kOwner = kKey;  ///< the name errors use
  /// One line for the documentation tables.
  static constexpr const char* kDoc =
      K == sim::PaperPlantKind::kNominal ? "the paper's eq. 57: x1' = x2, x2' = sin(x1) + x2 + b u"
      : K == sim::PaperPlantKind::kMatched ? "the paper's eq. 58: x1' = x2, x2' = 10 sin(0.5 x1) + "
                                             "cos(x2) + b u"
                                           : "the paper's eq. 59: x1' = x2 + sin(x1), x2' = 10 "
                                             "sin(0.5 x1) + cos(x2) + b u";
  /// The fields, in reading order.
  static constexpr auto kFields =
      std::tuple{number_field("b", &P::b, Domain::kNonZero, "", "input gain of x2' = h + b u"),
                 array_field("x0", &P::x0, Domain::kFinite, "", "initial state [x1, x2]")};
};

/// The keys of model "expression".
template <>
struct Describe<sim::ExpressionPlantParams>
    : Names<"expression", "expression",
            "x1' = x2 + g, x2' = h + b u; g, h muParser expressions in x1, x2, t, pi and the "
            "[plant.parameters]"> {
  using P = sim::ExpressionPlantParams;  ///< the described struct
  /// The fields, in reading order.
  static constexpr auto kFields = std::tuple{
      number_field("b", &P::b, Domain::kNonZero, "", "input gain of x2' = h + b u"),
      array_field("x0", &P::x0, Domain::kFinite, "", "initial state [x1, x2]"),
      text_field("g", &P::g, false, "g of x1' = x2 + g"),
      text_field("h", &P::h, true, "h of x2' = h + b u (without u)"),
      text_field("g_dot", &P::g_dot, false,
                 "g' along the trajectory, in x1, x2, u, t and the parameters; needed by "
                 "observer \"model\" when g is not constant")};
};

}  // namespace adrcsm
