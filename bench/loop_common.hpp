// adrcsm benchmarks: the closed loop shared by loop_bench and peers/adrcsm_loop.
//
// The paper's unmatched plant (eq. 59, b = 1, x(0) = 0)
//   x1' = x2 + sin(x1),   x2' = 10 sin(0.5 x1) + cos(x2) + u
// under the BRL (c1 = 10, eps = 30, a = 0.5) with the RESO (w0 = 10, forward Euler,
// e3_hat(0) = 0), xd = sin(t), T = 1 ms, one classic RK4 step per period, 10 s (10000
// samples). "final e1" is e1 = xd - x1 of the last sample, k = 9999 (t = 9.999 s).
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <numbers>

#include "sim/any_controller.hpp"
#include "sim/paper_plants.hpp"
#include "sim/reference.hpp"
#include "sim/simulate.hpp"

namespace adrcsm::bench {

inline constexpr double kSampleTime = 1e-3;
inline constexpr double kDuration = 10.0;
inline constexpr long kSamples = 10000;
inline constexpr double kC1 = 10.0, kEps = 30.0, kA = 0.5, kW0 = 10.0, kB0 = 1.0, kB = 1.0;

struct LoopResult {
  double final_e1 = 0.0;    ///< e1 of the last sample
  double sum_abs_e1 = 0.0;  ///< sum over the samples of |e1| (a checksum of the whole run)
  long samples = 0;
};

// ---------------------------------------------------------------------------------------
// (a), (b): through the library.
inline std::unique_ptr<sim::Plant> make_paper_plant() {
  return std::make_unique<sim::PaperPlant>(sim::PaperPlantKind::kUnmatched, kB,
                                           std::array<double, 2>{0.0, 0.0});
}

inline std::unique_ptr<sim::Plant> make_expression_plant() {
  sim::ExpressionPlantConfig cfg;
  cfg.g = "sin(x1)";
  cfg.h = "10*sin(0.5*x1)+cos(x2)";
  cfg.g_dot = "cos(x1)*(x2+sin(x1))";
  return std::make_unique<sim::ExpressionPlant>(cfg, kB, std::array<double, 2>{0.0, 0.0});
}

inline std::unique_ptr<sim::AnyController> make_brl_reso_controller() {
  return sim::make_controller({.c1 = kC1, .b0 = kB0}, BrlParams<double>{.epsilon = kEps, .a = kA},
                              ResoParams<double>{.omega0 = kW0});
}

inline sim::SimConfig loop_config() {
  sim::SimConfig cfg;
  cfg.duration = kDuration;
  cfg.sample_time = kSampleTime;
  cfg.substeps = 1;
  cfg.mode = sim::Mode::kSampled;
  cfg.record_e3 = false;  // the trace's true-disturbance column: the fused loop has none
  return cfg;
}

/// The sensors of the noisy variant: an encoder of 4096 counts a revolution with noise of
/// sd 1e-4 on y, noise of sd 1e-3 on the measured y'.
inline sim::InstrumentsSpec noisy_sensors() {
  sim::InstrumentsSpec spec;
  spec.y.counts_per_rev = 4096;
  spec.y.noise = 1e-4;
  spec.y_dot.noise = 1e-3;
  return spec;
}

/// One 10 s run through adrcsm::sim::simulate (io: the sensor layer, if any); the sink only
/// accumulates |e1| (and keeps the last e1). Resets the plant and the controller first, so every
/// call is the same run.
inline LoopResult run_library(sim::Plant& plant, sim::AnyController& ctl,
                              const sim::ReferenceSignal& ref, const sim::SimConfig& cfg,
                              sim::Instruments* io = nullptr) {
  plant.reset();
  ctl.reset();
  LoopResult out;
  const sim::SimStatus st = sim::simulate(
      plant, ref, {&ctl}, cfg,
      [&out](int, const sim::TraceRow& row) {
        out.sum_abs_e1 += std::abs(row.e1);
        out.final_e1 = row.e1;
      },
      {}, io);
  out.samples = st.ok() ? st.samples : -1;
  return out;
}

// ---------------------------------------------------------------------------------------
// (c): the same equations fused by hand into one loop, no virtual calls, no allocation.
// The arithmetic is written in the order the library evaluates it, so the two agree to
// rounding (and in practice bit for bit).
inline LoopResult run_fused() {
  const double T = kSampleTime, c1 = kC1, eps = kEps, a = kA, w0 = kW0, b0 = kB0, b = kB;
  const double two_a = 2.0 * a;
  double x1 = 0.0, x2 = 0.0;  // plant
  double z = 0.0;             // RESO: e3_hat = z + w0 e2
  LoopResult out;
  for (long k = 0; k < kSamples; ++k) {
    const double t = static_cast<double>(k) * T;
    // Reference xd = sin(t).
    const double sin_t = std::sin(t);
    const double xd = sin_t, xd_dot = std::cos(t), xd_ddot = -sin_t;
    // Sensors: y = x1, y' = x1' = x2 + sin(x1).
    const double e1 = xd - x1;
    const double e2 = xd_dot - (x2 + std::sin(x1));
    const double s = c1 * e1 + e2;
    // RESO estimate; z(0) = e3_hat(0) - w0 e2(0) with e3_hat(0) = 0.
    if (k == 0) z = -w0 * e2;
    const double e3_hat = z + w0 * e2;
    // BRL: eps B(s), B(s) = sqrt(m (2a - m)) + 2a asin(sqrt(m / 2a)) below 2a, (pi/2) m above.
    const double m = std::abs(s);
    const double bm = m >= two_a
                          ? std::numbers::pi / 2.0 * m
                          : std::sqrt(m * (two_a - m)) + two_a * std::asin(std::sqrt(m / two_a));
    const double sgn = static_cast<double>((0.0 < s) - (s < 0.0));
    const double u = (c1 * e2 + xd_ddot + e3_hat + eps * (bm * sgn)) / b0;
    out.sum_abs_e1 += std::abs(e1);
    out.final_e1 = e1;
    // RESO, forward Euler: z' = -w0 z - w0^2 e2 + w0 (b0 u - xd'').
    z += T * (-w0 * z + (-w0 * w0 * e2 + w0 * (b0 * u - xd_ddot)));
    // Plant, one classic RK4 step of T with u held.
    const double h = T;
    const double k1a = x2 + std::sin(x1);
    const double k1b = 10.0 * std::sin(0.5 * x1) + std::cos(x2) + b * u;
    const double y1a = x1 + 0.5 * h * k1a, y1b = x2 + 0.5 * h * k1b;
    const double k2a = y1b + std::sin(y1a);
    const double k2b = 10.0 * std::sin(0.5 * y1a) + std::cos(y1b) + b * u;
    const double y2a = x1 + 0.5 * h * k2a, y2b = x2 + 0.5 * h * k2b;
    const double k3a = y2b + std::sin(y2a);
    const double k3b = 10.0 * std::sin(0.5 * y2a) + std::cos(y2b) + b * u;
    const double y3a = x1 + h * k3a, y3b = x2 + h * k3b;
    const double k4a = y3b + std::sin(y3a);
    const double k4b = 10.0 * std::sin(0.5 * y3a) + std::cos(y3b) + b * u;
    x1 += h / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
    x2 += h / 6.0 * (k1b + 2.0 * k2b + 2.0 * k3b + k4b);
  }
  out.samples = kSamples;
  return out;
}

}  // namespace adrcsm::bench
