// adrcsm simulator: the plants of the paper's section 4.1 and a user-defined one.
#pragma once

#include <array>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include "plant.hpp"

namespace adrcsm::sim {

/// A single-channel plant x1' = x2 + g(x1, x2, t), x2' = h(x1, x2, t) + b u, described by
/// g, its total derivative g' (which may depend on u through x2') and h.
class TwoStatePlant : public Plant {
 public:
  TwoStatePlant(double b, std::array<double, 2> x0) : b_(b), x0_(x0) {}
  int channels() const override { return 1; }
  std::string channel_name(int) const override { return ""; }
  std::size_t state_size() const override { return 2; }
  std::vector<double> initial_state() const override { return {x0_[0], x0_[1]}; }
  void derivative(double t, std::span<const double> x, std::span<const double> u,
                  std::span<double> dx) const override;
  ChannelSample sample(int channel, double t, std::span<const double> x,
                       std::span<const double> u_prev) override;
  double b() const { return b_; }

  virtual double g(double x1, double x2, double t) const = 0;

 protected:
  // g at the last sampled state: the next RK4 step starts there and reuses it.
  struct GMemo {
    double t = std::numeric_limits<double>::quiet_NaN(), x1 = 0.0, x2 = 0.0, g = 0.0;
  };
  mutable GMemo g_memo_;
  template <class P>
  friend void rk4_two_state(const P& p, double t, double h, std::span<double> x, double bu);

 public:
  virtual double h(double x1, double x2, double t) const = 0;
  /// g' along the trajectory with input u; NaN where the plant does not know it.
  virtual double g_dot(double x1, double x2, double u, double t) const = 0;

 private:
  double b_;
  std::array<double, 2> x0_;
};

/// The paper's plants (b = 1, x(0) = 0 in the paper):
///   nominal   x1' = x2,            x2' = sin(x1) + x2 + b u                    (eq. 57)
///   matched   x1' = x2,            x2' = 10 sin(0.5 x1) + cos(x2) + b u        (eq. 58)
///   unmatched x1' = x2 + sin(x1),  x2' = 10 sin(0.5 x1) + cos(x2) + b u        (eq. 59)
enum class PaperPlantKind { kNominal, kMatched, kUnmatched };

class PaperPlant final : public TwoStatePlant {
 public:
  PaperPlant(PaperPlantKind kind, double b, std::array<double, 2> x0)
      : TwoStatePlant(b, x0), kind_(kind) {}
  double g(double x1, double x2, double t) const override;
  double h(double x1, double x2, double t) const override;
  double g_dot(double x1, double x2, double u, double t) const override;
  void step(double t, double h, std::span<double> x, std::span<const double> u) const override;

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

class ExpressionPlant final : public TwoStatePlant {
 public:
  /// Throws ExpressionError naming the expression ("g", "h", "g_dot"), the position and
  /// the offending token when one does not parse or uses an unknown name.
  ExpressionPlant(const ExpressionPlantConfig& config, double b, std::array<double, 2> x0);
  ~ExpressionPlant() override;
  double g(double x1, double x2, double t) const override;
  double h(double x1, double x2, double t) const override;
  double g_dot(double x1, double x2, double u, double t) const override;
  void step(double t, double h, std::span<double> x, std::span<const double> u) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A user expression that did not parse: which one, where, and why.
struct ExpressionError : std::runtime_error {
  ExpressionError(std::string which_, std::string message)
      : std::runtime_error(message), which(std::move(which_)) {}
  std::string which;
};

}  // namespace adrcsm::sim
