// adrcsm simulator: linear plants of order n, x' = A x + B u, y = C x + D u, written as
// matrices (model "state-space") or as a transfer function num(s) / den(s) (model
// "transfer-function", realised in controllable canonical form). docs/maths.md, plants.
//
// The controller acts on y'': such a plant must have relative degree 2 (C B = 0, C A B != 0,
// D = 0); the reader says which degree it has otherwise. In the controller's frame y = x1,
// y' = C A x, b = C A B and the lumped disturbance is e3 = -C A^2 x.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "adrcsm/describe.hpp"
#include "plant.hpp"

namespace adrcsm::sim {

/// The largest order of a linear plant.
inline constexpr std::size_t kMaxLinearOrder = 6;

/// How a linear plant steps between the simulator's samples.
enum class LinearIntegration {
  kRk4,    ///< the simulator's classic RK4 with u held, as every other plant
  kExact,  ///< the exact map of a held u: x <- exp(A h) x + int_0^h exp(A r) dr B u
};

/// The keys of model "state-space".
struct StateSpaceParams {
  std::vector<std::vector<double>> A;  ///< n x n, 1 <= n <= kMaxLinearOrder
  std::vector<double> B;               ///< n entries: the input's column
  std::vector<double> C;               ///< n entries: the output's row
  double D = 0.0;                      ///< feedthrough; must be 0 (relative degree 2)
  std::vector<double> x0;              ///< n entries; empty: zeros
  LinearIntegration integration = LinearIntegration::kRk4;  ///< how it steps
};

/// The keys of model "transfer-function": y / u = num(s) / den(s), coefficients from the
/// highest power of s down, as MATLAB's and python-control's tf() take them.
struct TransferFunctionParams {
  std::vector<double> num;  ///< numerator coefficients, degree m
  std::vector<double> den;  ///< denominator coefficients, degree n >= 1, den[0] != 0
  std::vector<double> x0;   ///< n entries of the canonical state; empty: zeros
  LinearIntegration integration = LinearIntegration::kRk4;  ///< how it steps
};

/// The realisation of a transfer function in controllable canonical form: with
/// den = a_n s^n + ... + a_0 and num = b_m s^m + ... + b_0 (m < n), x1 ... xn the phase
/// variables, x_i' = x_{i+1}, x_n' = -(a_0 x_1 + ... + a_{n-1} x_n) / a_n + u, and
/// y = (b_0 x_1 + ... + b_m x_{m+1}) / a_n. Leading zeros of num are dropped. Returns
/// (key, message) of the first problem (empty key: none): den of degree 0 or with a zero
/// leading coefficient, an improper or zero numerator, or an order above kMaxLinearOrder.
std::pair<std::string, std::string> realise(const TransferFunctionParams& tf,
                                            StateSpaceParams& out);

/// (key, message) of the first problem of p (empty key: none): sizes that do not agree (A
/// not square, B, C or x0 of another length than A's rows), D != 0, or a relative degree
/// other than 2, with the degree it has. C A^k B counts as 0 below 1e-12 of
/// |C| |A|^k |B| (2-norms), so a realisation's rounding is no degree of its own.
std::pair<std::string, std::string> state_space_problem(const StateSpaceParams& p);

/// A linear plant of relative degree 2 (file comment), one channel.
class StateSpacePlant final : public Plant {
 public:
  using Params = StateSpaceParams;  ///< its scenario keys
  /// The plant of p, which state_space_problem() passes.
  explicit StateSpacePlant(const Params& p);
  /// The state-space problem of p, as the scenario reader reports it (key, message).
  static std::pair<std::string, std::string> problem(const Params& p) {
    return state_space_problem(p);
  }

  int channels() const override { return 1; }
  std::string channel_name(int) const override { return ""; }
  std::size_t state_size() const override { return n_; }
  std::vector<double> initial_state() const override { return x0_; }
  void derivative(double t, std::span<const double> x, std::span<const double> u,
                  std::span<double> dx) const override;
  /// y = C x, y' = C A x (C B = 0), x2 = y', e3 = -C A^2 x.
  ChannelSample sample(int channel, double t, std::span<const double> x,
                       std::span<const double> u_prev) override;
  /// b = C A B.
  double nominal_b(int) const override { return b_; }
  /// RK4: the largest h with |R(h lambda)| <= 1 for every eigenvalue lambda of A with
  /// Re lambda < 0 (R the RK4 stability polynomial), +inf with none; exact: +inf.
  double max_stable_step() const override { return max_step_; }
  /// The exact map of a held u with integration = exact, else RK4.
  void step(double t, double h, std::span<double> x, std::span<const double> u) const override;
  /// Whether step() is the exact map of an input held over the step.
  bool exact_for_held_input() const override { return integration_ == LinearIntegration::kExact; }

  /// exp(A h) and int_0^h exp(A r) dr B, row-major: the exact map over a step of h.
  struct ExactMap {
    double h = -1.0;
    std::array<double, kMaxLinearOrder * kMaxLinearOrder> phi{};
    std::array<double, kMaxLinearOrder> gamma{};
  };
  /// The exact map over a step of h (exp of the augmented matrix [[A, B], [0, 0]] h).
  ExactMap exact_map(double h) const;

 private:
  std::size_t n_;
  std::array<double, kMaxLinearOrder * kMaxLinearOrder> a_{};  // row-major
  std::array<double, kMaxLinearOrder> b_col_{}, c_{}, ca_{}, caa_{};
  double b_;
  std::vector<double> x0_;
  LinearIntegration integration_;
  double max_step_;
  mutable ExactMap map_;  // the last step length's map
};

/// The model "transfer-function": a StateSpacePlant of its realisation.
struct TransferFunctionModel {
  using Params = TransferFunctionParams;  ///< its keys
  /// The realisation's problem, or that of its state space (key, message).
  static std::pair<std::string, std::string> problem(const Params& p);
  /// The plant.
  static std::unique_ptr<Plant> make(const Params& p);
};

}  // namespace adrcsm::sim

namespace adrcsm {

/// A linear plant's integration key, of member `member` of P.
template <class P>
constexpr auto integration_field(sim::LinearIntegration P::*member) noexcept {
  return choice_field(
      "integration", member,
      {{"rk4", sim::LinearIntegration::kRk4}, {"exact", sim::LinearIntegration::kExact}},
      "between samples: RK4 with u held, or the exact map of the held u (not with an "
      "actuator lag, an input disturbance or continuous mode)");
}

/// The keys every linear plant ends with, of P: x0 (described by `x0_doc`) and integration.
template <class P>
constexpr auto linear_plant_tail(const char* x0_doc) noexcept {
  return std::tuple{list_field("x0", &P::x0, sim::kMaxLinearOrder, false, x0_doc),
                    integration_field(&P::integration)};
}

/// The keys of model "state-space".
template <>
struct Describe<sim::StateSpaceParams>
    : Names<"state-space", "state-space",
            "x' = A x + B u, y = C x of order 2 to 6 and relative degree 2; entries numbers or "
            "expressions in pi and the [plant.parameters]"> {
  using P = sim::StateSpaceParams;  ///< the described struct
  /// The smallest table of the model: the double integrator y'' = u.
  static constexpr const char* kRequiredExample = "A = [[0, 1], [0, 0]]\nB = [0, 1]\nC = [1, 0]\n";
  /// The fields, in reading order.
  static constexpr auto kFields = std::tuple_cat(
      std::tuple{
          list_field("A", &P::A, sim::kMaxLinearOrder, true, "the state matrix, n rows of n"),
          list_field("B", &P::B, sim::kMaxLinearOrder, true, "the input column, n entries"),
          list_field("C", &P::C, sim::kMaxLinearOrder, true, "the output row, n entries"),
          number_field("D", &P::D, Domain::kFinite, "", "feedthrough; must be 0")},
      linear_plant_tail<P>("initial state, n entries"));
};

/// The keys of model "transfer-function".
template <>
struct Describe<sim::TransferFunctionParams>
    : Names<"transfer-function", "transfer-function",
            "y / u = num(s) / den(s), coefficients from the highest power down, relative "
            "degree 2, in controllable canonical form"> {
  using P = sim::TransferFunctionParams;  ///< the described struct
  /// The smallest table of the model: the double integrator 1 / s^2.
  static constexpr const char* kRequiredExample = "num = [1]\nden = [1, 0, 0]\n";
  /// The fields, in reading order.
  static constexpr auto kFields = std::tuple_cat(
      std::tuple{list_field("num", &P::num, sim::kMaxLinearOrder, true,
                            "numerator coefficients, highest power of s first"),
                 list_field("den", &P::den, sim::kMaxLinearOrder + 1, true,
                            "denominator coefficients, highest power of s first; degree 2 to 6")},
      linear_plant_tail<P>("initial canonical state (x1 = the phase variable), n entries"));
};

}  // namespace adrcsm
