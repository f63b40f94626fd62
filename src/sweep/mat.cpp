#include "sweep/mat.hpp"

#include <cmath>

namespace adrcsm::sweep {

SweepTable::SweepTable(const std::vector<std::string>& swept,
                       const std::vector<std::string>& metrics)
    : metrics_(metrics) {
  auto& c = table_.columns;
  c.push_back({"run", {}, {}, false});
  for (const auto& key : swept) c.push_back({key, {}, {}, false});
  c.push_back({"controller", {}, {}, true});
  c.push_back({"channel", {}, {}, true});
  c.push_back({"completed", {}, {}, false});
  c.push_back({"reason", {}, {}, true});
  for (const auto& m : metrics) c.push_back({m, {}, {}, false});
}

void SweepTable::add(long run, const std::vector<double>& values, const report::ControllerResult& r,
                     const report::ChannelMetrics& channel) {
  auto& c = table_.columns;
  std::size_t k = 0;
  c[k++].numbers.push_back(static_cast<double>(run));
  for (const double v : values) c[k++].numbers.push_back(v);
  c[k++].texts.push_back(r.name);
  c[k++].texts.push_back(channel.channel);
  c[k++].numbers.push_back(r.status.ok() ? 1.0 : 0.0);
  c[k++].texts.push_back(sim::reason_key(r.status.reason));
  const bool invalid = r.status.reason == sim::StopReason::kInvalidDraw;
  for (const auto& m : metrics_) {
    const double v = invalid ? std::nan("") : report::metric_value(channel.metrics, m);
    c[k++].numbers.push_back(std::isfinite(v) ? v : std::nan(""));
  }
}

}  // namespace adrcsm::sweep
