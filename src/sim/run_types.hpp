// adrcsm simulator: what a run is configured with, what it delivers and how it ended.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace adrcsm::sim {

enum class Mode { kSampled, kContinuous };

struct SimConfig {
  double duration = 10.0;     ///< [s]
  double sample_time = 1e-3;  ///< controller period T [s]
  int substeps = 1;           ///< RK4 steps of the plant per period
  Mode mode = Mode::kSampled;
  double state_bound = 1e8;  ///< |x_i| above this stops the run as diverged
  /// Seed of the sensors' noise (instruments.hpp); a sweep derives one a run from it.
  std::uint64_t seed = 1;
  /// Record the true e3 in the trace. Off, the e3 column is NaN unless an observer reads
  /// the model's e3, and the plant skips computing it (sweeps, benchmarks).
  bool record_e3 = true;
};

/// Samples of a run: N = round(duration / sample_time).
long sample_count(const SimConfig& config);

struct TraceRow {
  double t, x1, x2, xd, e1, e2, s, u, e3_hat, e3;
  double y_meas, y_dot_meas, u_applied;  ///< what the sensors read, what the plant got
};

/// The trace schema: each column's name in trace files and its member, in file order.
struct TraceColumn {
  const char* name;
  double TraceRow::*member;
};
inline constexpr TraceColumn kTraceColumns[] = {{"t", &TraceRow::t},
                                                {"x1", &TraceRow::x1},
                                                {"x2", &TraceRow::x2},
                                                {"xd", &TraceRow::xd},
                                                {"e1", &TraceRow::e1},
                                                {"e2", &TraceRow::e2},
                                                {"s", &TraceRow::s},
                                                {"u", &TraceRow::u},
                                                {"e3_hat", &TraceRow::e3_hat},
                                                {"e3", &TraceRow::e3},
                                                {"y_meas", &TraceRow::y_meas},
                                                {"y_dot_meas", &TraceRow::y_dot_meas},
                                                {"u_applied", &TraceRow::u_applied}};
static_assert(sizeof(kTraceColumns) / sizeof(kTraceColumns[0]) * sizeof(double) == sizeof(TraceRow),
              "every TraceRow member is a trace column");

/// Receives each channel's row at each sample, in time order.
using TraceSink = std::function<void(int channel, const TraceRow& row)>;

/// Why a run ended.
enum class StopReason {
  kCompleted,        ///< every sample was computed
  kStateNotFinite,   ///< a plant or observer state became NaN or infinite
  kStateBound,       ///< a state left |x_i| <= state_bound
  kControllerFault,  ///< a controller reported a fault (see faults)
  kInvalidDraw,      ///< not run: a sweep's random draw left its key's range (message says)
};

/// The reason's key as sweep.csv writes it: "completed", "state-not-finite",
/// "state-bound", "controller-fault", "invalid-draw".
const char* reason_key(StopReason reason);

struct SimStatus {
  StopReason reason = StopReason::kCompleted;
  long samples = 0;       ///< rows delivered per channel
  double stop_time = 0;   ///< time of the last row delivered
  double fault_time = 0;  ///< when the run stopped: the faulty sample or stage, or t + T
  int channel = -1;       ///< the channel whose controller faulted, -1 otherwise
  unsigned faults = 0;    ///< the controller's fault bits (Fault), 0 otherwise
  std::string message;    ///< why the run stopped early, in one line

  bool ok() const { return reason == StopReason::kCompleted; }
};

/// Called with the fraction of the run done, about every 1% of it.
using Progress = std::function<void(double)>;

}  // namespace adrcsm::sim
