#include "state_space.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <limits>
#include <unsupported/Eigen/MatrixFunctions>

#include "text.hpp"

namespace adrcsm::sim {
namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

Matrix matrix_of(const std::vector<std::vector<double>>& rows) {
  const auto n = static_cast<Eigen::Index>(rows.size());
  Matrix m(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      m(i, j) = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  return m;
}

Vector vector_of(const std::vector<double>& v) {
  return Eigen::Map<const Vector>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::string entries(std::size_t k) { return std::to_string(k) + (k == 1 ? " entry" : " entries"); }

// Why every relative degree but 2 is refused, the end of each such error.
constexpr const char* kNeedsDegree2 = "the controller acts on y'' and needs relative degree 2";

// The index of num's first nonzero coefficient (num.size() where every one is 0).
std::size_t first_nonzero(const std::vector<double>& num) {
  std::size_t first = 0;
  while (first < num.size() && num[first] == 0.0) ++first;
  return first;
}

// The RK4 stability polynomial R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24.
double rk4_gain(std::complex<double> z) {
  return std::abs(1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0))));
}

// The largest h with |R(h lambda)| <= 1 from 0 on, for lambda != 0 with Re lambda <= 0 (the
// RK4 region meets the ray h lambda in one segment from 0; |h lambda| < 3 on it).
double rk4_limit(std::complex<double> lambda) {
  const double r = std::abs(lambda);
  double lo = 0.0, hi = 3.0 / r;
  for (double h = 1e-3 / r; h < 3.0 / r; h *= 1.01)
    if (rk4_gain(h * lambda) > 1.0) {
      hi = h;
      break;
    } else {
      lo = h;
    }
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (rk4_gain(mid * lambda) > 1.0 ? hi : lo) = mid;
  }
  return lo;
}

}  // namespace

std::pair<std::string, std::string> state_space_problem(const StateSpaceParams& p) {
  const std::size_t n = p.A.size();
  for (std::size_t i = 0; i < n; ++i)
    if (p.A[i].size() != n)
      return {"A", "not square: row " + std::to_string(i + 1) + " has " + entries(p.A[i].size()) +
                       " and A has " + std::to_string(n) + " rows"};
  const std::string shape = "A is " + std::to_string(n) + " x " + std::to_string(n);
  for (const auto& [key, v] :
       {std::pair<const char*, const std::vector<double>*>{"B", &p.B}, {"C", &p.C}, {"x0", &p.x0}})
    if (v->size() != n && !(v->empty() && std::string(key) == "x0"))
      return {key,
              entries(v->size()) + "; " + shape + ", so " + key + " needs " + std::to_string(n)};
  if (p.D != 0.0)
    return {"D", six_digits(p.D) + " is not 0: y = C x + D u then has relative degree 0; " +
                     kNeedsDegree2};
  const Matrix a = matrix_of(p.A);
  const Vector b = vector_of(p.B), c = vector_of(p.C);
  // C A^k B, k = 0 .. n-1, each against its scale |C| |A|^k |B|.
  Vector v = b;
  const double norm_a = a.operatorNorm();
  double scale = c.norm() * b.norm();
  std::size_t degree = 0;
  std::string zeros;
  for (std::size_t k = 0; k < n && degree == 0; ++k) {
    const double m = c.dot(v);
    if (std::abs(m) > 1e-12 * scale)
      degree = k + 1;
    else
      zeros +=
          std::string(zeros.empty() ? "" : " = ") + (k == 0   ? "C B"
                                                     : k == 1 ? "C A B"
                                                              : "C A^" + std::to_string(k) + " B");
    v = a * v;
    scale *= norm_a;
  }
  if (degree == 0)
    return {"C", zeros + " = 0: the input does not reach the output (no relative degree)"};
  if (degree == 1)
    return {"C", "relative degree 1 (C B = " + six_digits(c.dot(b)) +
                     " is not 0): " + kNeedsDegree2 + " (C B = 0, C A B != 0)"};
  if (degree > 2)
    return {"C", "relative degree " + std::to_string(degree) + " (" + zeros +
                     " = 0): " + kNeedsDegree2 + " (C B = 0, C A B != 0)"};
  return {};
}

StateSpacePlant::StateSpacePlant(const Params& p)
    : n_(p.A.size()), integration_(p.integration), max_step_(0.0) {
  const Matrix a = matrix_of(p.A);
  const Vector b = vector_of(p.B), c = vector_of(p.C);
  const Vector ca = a.transpose() * c, caa = a.transpose() * ca;
  for (std::size_t i = 0; i < n_; ++i) {
    for (std::size_t j = 0; j < n_; ++j) a_[i * kMaxLinearOrder + j] = p.A[i][j];
    const auto e = static_cast<Eigen::Index>(i);
    b_col_[i] = b(e);
    c_[i] = c(e);
    ca_[i] = ca(e);
    caa_[i] = caa(e);
  }
  b_ = ca.dot(b);
  x0_ = p.x0.empty() ? std::vector<double>(n_, 0.0) : p.x0;
  max_step_ = std::numeric_limits<double>::infinity();
  if (integration_ == LinearIntegration::kRk4) {
    const Eigen::EigenSolver<Matrix> eigen(a, false);
    for (const std::complex<double> lambda : eigen.eigenvalues())
      if (lambda.real() <= 0.0 && lambda != 0.0)
        max_step_ = std::min(max_step_, 0.9 * rk4_limit(lambda));
  }
}

void StateSpacePlant::derivative(double, std::span<const double> x, std::span<const double> u,
                                 std::span<double> dx) const {
  for (std::size_t i = 0; i < n_; ++i) {
    double sum = b_col_[i] * u[0];
    for (std::size_t j = 0; j < n_; ++j) sum += a_[i * kMaxLinearOrder + j] * x[j];
    dx[i] = sum;
  }
}

ChannelSample StateSpacePlant::sample(int, double, std::span<const double> x,
                                      std::span<const double>) {
  ChannelSample out;
  double y = 0.0, y_dot = 0.0, y_ddot_free = 0.0;
  for (std::size_t i = 0; i < n_; ++i) {
    y += c_[i] * x[i];
    y_dot += ca_[i] * x[i];
    y_ddot_free += caa_[i] * x[i];
  }
  out.y = out.x1 = y;
  out.y_dot = out.x1_dot = out.x2 = y_dot;
  if (disturbance_wanted()) out.e3 = -y_ddot_free;
  return out;
}

StateSpacePlant::ExactMap StateSpacePlant::exact_map(double h) const {
  const auto n = static_cast<Eigen::Index>(n_);
  Matrix m = Matrix::Zero(n + 1, n + 1);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j)
      m(i, j) = a_[static_cast<std::size_t>(i) * kMaxLinearOrder + static_cast<std::size_t>(j)] * h;
    m(i, n) = b_col_[static_cast<std::size_t>(i)] * h;
  }
  const Matrix e = m.exp();
  ExactMap out;
  out.h = h;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j)
      out.phi[static_cast<std::size_t>(i) * kMaxLinearOrder + static_cast<std::size_t>(j)] =
          e(i, j);
    out.gamma[static_cast<std::size_t>(i)] = e(i, n);
  }
  return out;
}

void StateSpacePlant::step(double t, double h, std::span<double> x,
                           std::span<const double> u) const {
  if (integration_ != LinearIntegration::kExact) {
    Plant::step(t, h, x, u);
    return;
  }
  if (map_.h != h) map_ = exact_map(h);
  std::array<double, kMaxLinearOrder> next{};
  for (std::size_t i = 0; i < n_; ++i) {
    double sum = map_.gamma[i] * u[0];
    for (std::size_t j = 0; j < n_; ++j) sum += map_.phi[i * kMaxLinearOrder + j] * x[j];
    next[i] = sum;
  }
  for (std::size_t i = 0; i < n_; ++i) x[i] = next[i];
}

std::pair<std::string, std::string> realise(const TransferFunctionParams& tf,
                                            StateSpaceParams& out) {
  if (tf.den.size() < 2)
    return {"den", "degree 0 (one coefficient): a transfer function of order 0 has no state"};
  if (tf.den[0] == 0.0)
    return {"den",
            "the leading coefficient is 0: den's length sets its degree, so write it "
            "without leading zeros"};
  const std::size_t first = first_nonzero(tf.num);
  if (first == tf.num.size()) return {"num", "every coefficient is 0: y does not depend on u"};
  const std::size_t n = tf.den.size() - 1, m = tf.num.size() - 1 - first;
  if (m >= n)
    return {"num", "degree " + std::to_string(m) + " is not below den's degree " +
                       std::to_string(n) + ": the transfer function is not strictly proper"};
  const double an = tf.den[0];
  out.A.assign(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i + 1 < n; ++i) out.A[i][i + 1] = 1.0;
  for (std::size_t j = 0; j < n; ++j) out.A[n - 1][j] = -tf.den[n - j] / an;
  out.B.assign(n, 0.0);
  out.B[n - 1] = 1.0;
  out.C.assign(n, 0.0);
  for (std::size_t j = 0; j <= m; ++j) out.C[j] = tf.num[tf.num.size() - 1 - j] / an;
  out.D = 0.0;
  out.x0 = tf.x0;
  out.integration = tf.integration;
  return {};
}

std::pair<std::string, std::string> TransferFunctionModel::problem(const Params& p) {
  StateSpaceParams ss;
  if (auto problem = realise(p, ss); !problem.first.empty()) return problem;
  // realise() found a nonzero coefficient.
  const std::size_t n = p.den.size() - 1, m = p.num.size() - 1 - first_nonzero(p.num);
  if (n - m != 2)
    return {"num", "relative degree " + std::to_string(n - m) + " (den's degree " +
                       std::to_string(n) + " - num's " + std::to_string(m) + "): " + kNeedsDegree2};
  return state_space_problem(ss);  // x0's length is all that is left to disagree
}

std::unique_ptr<Plant> TransferFunctionModel::make(const Params& p) {
  StateSpaceParams ss;
  realise(p, ss);
  return std::make_unique<StateSpacePlant>(ss);
}

}  // namespace adrcsm::sim
