#include "envelope.hpp"

#include <cmath>
#include <fstream>

#include "figure_support.hpp"

namespace adrcsm::report::detail {

std::string envelope(const std::filesystem::path& csv, const Columns& c, const Series& s,
                     bool log_y, std::vector<Panel>& panels) {
  std::ifstream in(csv);
  std::string line;
  if (!in || !std::getline(in, line)) return fmt::format("cannot read CSV file '{}'", csv.string());
  std::vector<std::string_view> fields;
  std::size_t needed = std::max({c.bin, c.x, c.y});
  for (const auto& [k, coefficient] : c.plus) needed = std::max(needed, k);
  for (std::size_t row = 0; std::getline(in, line);) {
    if (trim(line).empty()) continue;
    split(line, fields);
    const std::size_t r = row++;
    if (fields.size() <= needed) continue;
    const auto b = value_of(fields[c.bin]), x = value_of(fields[c.x]), y0 = value_of(fields[c.y]);
    if (!b || !x || !y0) continue;
    double y = *y0;
    bool missing = false;
    for (const auto& [k, coefficient] : c.plus) {
      const auto v = value_of(fields[k]);
      if (!v) missing = true;
      if (v) y += coefficient * *v;
    }
    if (s.absolute) y = std::abs(y);
    if (missing || !std::isfinite(y) || (log_y && !(y > 0.0))) continue;
    for (Panel& p : panels) p.add(*b, {r, *x, y});
  }
  if (in.bad()) return fmt::format("error reading CSV file '{}'", csv.string());
  return "";
}

}  // namespace adrcsm::report::detail
