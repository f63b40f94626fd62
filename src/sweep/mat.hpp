// adrcsm sweep: sweep.csv's table kept in memory for sweep.mat (report/mat.hpp).
#pragma once

#include <string>
#include <vector>

#include "report/mat.hpp"
#include "report/writers.hpp"

namespace adrcsm::sweep {

/// The columns of sweep.csv, row by row: run, the swept keys, controller, channel,
/// completed (1 or 0), reason and the metrics (NaN where sweep.csv has nan or is empty).
class SweepTable {
 public:
  SweepTable(const std::vector<std::string>& swept, const std::vector<std::string>& metrics);
  void add(long run, const std::vector<double>& values, const report::ControllerResult& r,
           const report::ChannelMetrics& channel);
  const report::MatTable& table() const { return table_; }

 private:
  report::MatTable table_;
  std::vector<std::string> metrics_;
};

}  // namespace adrcsm::sweep
