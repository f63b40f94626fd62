// adrcsm: LESO of order N + 1, the linear extended state observer of a plant of order N from
// its output alone (leso.hpp is its N = 2 case in closed form; observers.hpp has what every
// observer does).
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>

#include "../observer_base.hpp"
#include "../surface.hpp"
#include "leso.hpp"

namespace adrcsm {

namespace detail {

/// G_k(h) = int_0^h exp(-x) x^k / k! dx = 1 - exp(-h) sum_(j <= k) h^j / j!, h >= 0: below
/// h = k + 1 as exp(-h) sum_(j > k) h^j / j! (positive terms, no cancellation), above it as
/// the difference (what is subtracted is below about 1/2 there).
template <std::floating_point T>
T incomplete_gamma_ratio(int k, T h) noexcept {
  T term = std::exp(-h);  // exp(-h) h^j / j!, from j = 0
  if (h > T(k + 1)) {
    T sum = term;
    for (int j = 1; j <= k; ++j) sum += (term *= h / T(j));
    return T(1) - sum;
  }
  for (int j = 1; j <= k; ++j) term *= h / T(j);
  T sum = T(0);
  for (int j = k + 1; j < k + 200; ++j) {
    term *= h / T(j);
    sum += term;
    if (term <= std::numeric_limits<T>::epsilon() * sum * T(0.01)) break;
  }
  return sum;
}

}  // namespace detail

/// Linear extended state observer of order N + 1 (Gao's bandwidth parameterisation) for a
/// plant of order N, y^(N) = f + b0 u, from y alone. It estimates (y, y', ..., y^(N-1), f):
///
///   z_i' = z_(i+1) + l_(i+1) (y - z_0)          (i < N - 1)
///   z_(N-1)' = z_N + b0 u + l_N (y - z_0),      z_N' = l_(N+1) (y - z_0),
///   l_i = C(N+1, i) omega0^i                    (characteristic polynomial (s + omega0)^(N+1)),
///
/// and returns e3_hat = -z_N and rate_estimates() = (z_1, ..., z_(N-1)). Starts at
/// z = (y(0), 0, ..., 0). N = 2 is Leso's observer (the same equations; leso.hpp's closed
/// forms, this class's general ones).
///
/// The zero-order hold is exact: in the coordinates z_i / omega0^i the matrix is omega0 M~
/// with M~ an integer matrix whose M~ + I is nilpotent, so exp(M~ h) = exp(-h) sum_k
/// (M~ + I)^k h^k / k! (k <= N) and its integral sum_k (M~ + I)^k G_k(h), h = omega0 dt
/// (docs/maths.md, "LESO of order n + 1"). Every entry is a sum of N + 1 terms scaled by the
/// bandwidth's powers only through the diagonal coordinate change. Against a 60-digit matrix
/// exponential the entries are within 2e-16 in double for h <= 0.03 and 4e-13 at N = 6,
/// h = 12; in float within 6e-6 at N = 6, h = 1 and 2e-4 in the y column at N = 6, h = 12
/// (cancellation in the sum), so float firmware wants a small h or LESO's N = 2 closed form.
/// In float, w0^N T reaches observer_state_limit() (1.8e19) sooner than in double: at N = 6,
/// w0 = 3000, T = 1e-4 an entry of Phi is 2.8e21 and one sample's innovation restarts it.
template <std::floating_point T, int N>
requires PlantOrder<N>
class LesoN : public detail::ObserverBase<T, LesoParams<T>, N + 1, true> {
  using Base = detail::ObserverBase<T, LesoParams<T>, N + 1, true>;
  using Base::p_;
  static constexpr std::size_t kN = N + 1;  // states

 public:
  using typename Base::State;
  static constexpr int kOrder = N;  ///< the plant order it observes

  /// The observer of parameters p (enforce()s p.validate()), its gains computed once.
  explicit LesoN(const LesoParams<T>& p = {}) : Base(p) {
    T power = T(1);
    for (std::size_t i = 0; i < kN; ++i) {
      power *= p_.omega0;
      gains_[i] = T(binomial(N + 1, static_cast<int>(i) + 1)) * power;
    }
  }

  /// The gains l_1 ... l_(N+1).
  [[nodiscard]] const State& gains() const noexcept { return gains_; }
  /// (z_1, ..., z_(N-1)), the estimates of y', ..., y^(N-1).
  [[nodiscard]] std::array<T, N - 1> rate_estimates() const noexcept {
    std::array<T, N - 1> r{};
    for (std::size_t i = 0; i + 1 < N; ++i) r[i] = z_[i + 1];
    return r;
  }
  /// e3_hat = -z_N; reads no signal.
  [[nodiscard]] T estimate(const ObserverSignals<T>&) const noexcept { return -z_[N]; }
  /// z(0) = (y(0), 0, ..., 0).
  void start(const ObserverSignals<T>& sig) noexcept {
    z_ = {};
    z_[0] = sig.y;
    started_ = true;
  }
  /// false: z went non-finite or out of range; the observer restarts from the next sample's y.
  bool advance(const ObserverSignals<T>& sig, T u, T dt) noexcept {
    if (!started_) start(sig);
    if (p_.method == Discretization::kZeroOrderHold) {
      if (dt != zoh_dt_ || sig.b0 != zoh_b0_) build_zoh(dt, sig.b0);
      State next{};
      for (std::size_t i = 0; i < kN; ++i) {
        T v = gamma_u_[i] * u + gamma_y_[i] * sig.y;
        for (std::size_t j = 0; j < kN; ++j) v += phi_[i][j] * z_[j];
        next[i] = v;
      }
      z_ = next;
    } else {
      const State d = rates(sig, u);
      for (std::size_t i = 0; i < kN; ++i) z_[i] += dt * d[i];
    }
    if (detail::state_in_range(z_)) return true;
    reset();
    return false;
  }
  /// z.
  [[nodiscard]] State state() const noexcept { return z_; }
  /// z = x, started; x is not checked.
  void set_state(const State& x) noexcept {
    z_ = x;
    started_ = true;
  }
  /// z' of the dynamics above at sig.y, sig.b0 and the applied u.
  [[nodiscard]] State rates(const ObserverSignals<T>& sig, T u) const noexcept {
    const State& l = gains_;
    const T innovation = sig.y - z_[0];
    State d{};
    for (std::size_t i = 0; i + 1 < kN; ++i) d[i] = z_[i + 1] + l[i] * innovation;
    d[N - 1] += sig.b0 * u;
    d[N] = l[N] * innovation;
    return d;
  }
  /// 2 / omega0 for forward Euler (every pole at -omega0), +inf for the zero-order hold.
  [[nodiscard]] T max_stable_step() const noexcept { return this->euler_limit(T(2) / p_.omega0); }
  /// z = 0, unstarted: the next advance() starts from its sample's y.
  void reset() noexcept {
    z_ = {};
    started_ = false;
  }

 private:
  static constexpr long binomial(int n, int k) noexcept {
    long r = 1;
    for (int j = 1; j <= k; ++j) r = r * (n - k + j) / j;
    return r;
  }

  // Phi = D E D^-1 and Gamma = D F D^-1 / omega0 (D = diag(omega0^i)), with E = exp(M~ h)
  // and F = int_0^h exp(M~ x) dx from the nilpotent K = M~ + I: E = exp(-h) sum_k K^k h^k /
  // k!, F = sum_k K^k G_k(h). u enters z_(N-1) with b0; y enters with L, whose scaled form
  // is omega0 times the integers C(N+1, i+1).
  void build_zoh(T dt, T b0) noexcept {
    using Matrix = std::array<std::array<T, kN>, kN>;
    const T w = p_.omega0, h = w * dt, decay = std::exp(-h);
    Matrix k_mat{};  // K = M~ + I: M~_(i,i+1) = 1, M~_(i,0) = -C(N+1, i+1)
    for (std::size_t i = 0; i < kN; ++i) {
      k_mat[i][i] += T(1);
      if (i + 1 < kN) k_mat[i][i + 1] += T(1);
      k_mat[i][0] -= T(binomial(N + 1, static_cast<int>(i) + 1));
    }
    Matrix power{}, e{}, f{};
    for (std::size_t i = 0; i < kN; ++i) power[i][i] = T(1);
    T coefficient = decay;  // exp(-h) h^k / k!
    for (int k = 0; k <= N; ++k) {
      const T g = detail::incomplete_gamma_ratio(k, h);
      for (std::size_t i = 0; i < kN; ++i)
        for (std::size_t j = 0; j < kN; ++j) {
          e[i][j] += coefficient * power[i][j];
          f[i][j] += g * power[i][j];
        }
      coefficient *= h / T(k + 1);
      Matrix next{};
      for (std::size_t i = 0; i < kN; ++i)
        for (std::size_t m = 0; m < kN; ++m)
          if (power[i][m] != T(0))
            for (std::size_t j = 0; j < kN; ++j) next[i][j] += power[i][m] * k_mat[m][j];
      power = next;
    }
    std::array<T, kN> scale{};  // omega0^i
    scale[0] = T(1);
    for (std::size_t i = 1; i < kN; ++i) scale[i] = scale[i - 1] * w;
    for (std::size_t i = 0; i < kN; ++i) {
      for (std::size_t j = 0; j < kN; ++j) phi_[i][j] = e[i][j] * (scale[i] / scale[j]);
      T fy = T(0);
      for (std::size_t j = 0; j < kN; ++j)
        fy += f[i][j] * T(binomial(N + 1, static_cast<int>(j) + 1));
      gamma_y_[i] = scale[i] * fy;
      gamma_u_[i] = b0 * f[i][N - 1] * (scale[i] / (scale[N - 1] * w));
    }
    zoh_dt_ = dt;
    zoh_b0_ = b0;
  }

  State gains_{};  // l_1 ... l_(N+1)
  State z_{};
  bool started_ = false;
  std::array<std::array<T, kN>, kN> phi_{};
  std::array<T, kN> gamma_u_{}, gamma_y_{};
  T zoh_dt_ = std::numeric_limits<T>::quiet_NaN();
  T zoh_b0_ = std::numeric_limits<T>::quiet_NaN();
};

}  // namespace adrcsm
