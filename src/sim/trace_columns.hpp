// adrcsm simulator: traces kept in memory, column by column (the Python module, the MEX
// functions and the .mat outputs).
#pragma once

#include <cstddef>
#include <iterator>
#include <vector>

#include "run_types.hpp"

namespace adrcsm::sim {

/// One controller channel's trace, column by column (kTraceColumns order).
struct TraceColumns {
  std::vector<double> column[std::size(kTraceColumns)];
  long count = 0;  ///< rows offered, including those decimation dropped

  /// Keeps every decimate-th row offered, as the trace CSV does.
  void add(const TraceRow& row, long decimate) {
    if (count++ % decimate != 0) return;
    for (std::size_t i = 0; i < std::size(kTraceColumns); ++i)
      column[i].push_back(row.*(kTraceColumns[i].member));
  }
};

/// Every controller's and channel's trace of one scenario run: add() is the body of a row
/// sink (run::ScenarioRowSink). Each column is reserved for the whole run on its first row.
class ScenarioTraces {
 public:
  /// `controllers` runs of `samples` samples each, keeping every decimate-th row.
  ScenarioTraces(std::size_t controllers, long samples, long decimate)
      : traces_(controllers),
        decimate_(decimate),
        rows_(samples / decimate + (samples % decimate != 0 ? 1 : 0)) {}

  void add(std::size_t controller, int channel, const TraceRow& row) {
    TraceColumns& c = at(controller, static_cast<std::size_t>(channel));
    if (c.count == 0)
      for (auto& column : c.column) column.reserve(static_cast<std::size_t>(rows_));
    c.add(row, decimate_);
  }
  /// A controller channel's trace; empty if its run stopped before the first row.
  TraceColumns& at(std::size_t controller, std::size_t channel) {
    auto& channels = traces_[controller];
    if (channels.size() <= channel) channels.resize(channel + 1);
    return channels[channel];
  }

 private:
  std::vector<std::vector<TraceColumns>> traces_;  // [controller][channel]
  long decimate_, rows_;
};

}  // namespace adrcsm::sim
