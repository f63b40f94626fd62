// adrcsm simulator: the data reference (data_reference.hpp, reference.hpp).
#include "data_reference.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "reference.hpp"

namespace adrcsm::sim {
namespace {

constexpr std::size_t kMaxRows = 10'000'000;
constexpr std::uintmax_t kMaxBytes = std::uintmax_t{1} << 30;  // 1 GiB

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trimmed(line.substr(start, comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

double finite_number(const std::string& text, int line, std::size_t column) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  // ERANGE on underflow too (1e-310, a subnormal): only an overflow to HUGE_VAL is refused.
  if (text.empty() || end != begin + text.size() || !std::isfinite(v) ||
      (errno == ERANGE && std::abs(v) == HUGE_VAL))
    throw ReferenceDataError(
        line, "field " + std::to_string(column + 1) + " (\"" + text + "\") is not a finite number");
  return v;
}

}  // namespace

ReferenceData read_reference_data(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw ReferenceDataError(0, "is not a regular file");  // a device or a pipe may never end
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxBytes)
    throw ReferenceDataError(
        0, std::to_string(size) + " bytes; the limit is " + std::to_string(kMaxBytes));
  std::ifstream in(path);
  if (!in) throw ReferenceDataError(0, std::string("cannot be read: ") + std::strerror(errno));
  ReferenceData d;
  std::vector<std::vector<double>*> columns;
  std::string line;
  int number = 0, header_line = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 BOM
    const std::string text = trimmed(line);
    if (text.empty() || text[0] == '#') continue;
    const std::vector<std::string> f = fields(text);
    if (columns.empty()) {
      header_line = number;
      if (f == std::vector<std::string>{"t", "xd"}) {
        columns = {&d.t, &d.xd};
      } else if (f == std::vector<std::string>{"t", "xd", "xd_dot", "xd_ddot"}) {
        columns = {&d.t, &d.xd, &d.xd_dot, &d.xd_ddot};
      } else {
        throw ReferenceDataError(number,
                                 "the header must be \"t,xd\" or \"t,xd,xd_dot,xd_ddot\", "
                                 "not \"" +
                                     text + "\"");
      }
      continue;
    }
    if (f.size() != columns.size())
      throw ReferenceDataError(number, std::to_string(f.size()) + " fields; the header (line " +
                                           std::to_string(header_line) + ") has " +
                                           std::to_string(columns.size()));
    if (d.t.size() == kMaxRows)
      throw ReferenceDataError(number, "more than " + std::to_string(kMaxRows) + " rows");
    for (std::size_t c = 0; c < f.size(); ++c)
      columns[c]->push_back(finite_number(f[c], number, c));
    if (d.t.size() >= 2 && !(d.t.back() > d.t[d.t.size() - 2]))
      throw ReferenceDataError(number, "t = " + f[0] + " does not increase from the row before");
  }
  if (columns.empty()) throw ReferenceDataError(0, "no header \"t,xd\" or \"t,xd,xd_dot,xd_ddot\"");
  if (d.t.size() < 2)
    throw ReferenceDataError(0, "2 rows at least; the file has " + std::to_string(d.t.size()));
  return d;
}

std::vector<std::array<double, 3>> prefilter_states(const ReferenceData& d, double bandwidth) {
  std::vector<std::array<double, 3>> states(d.t.size());
  states[0] = {d.xd[0], 0.0, 0.0};
  for (std::size_t i = 0; i + 1 < d.t.size(); ++i) {
    const double span = d.t[i + 1] - d.t[i];
    states[i + 1] =
        prefilter_advance(states[i], d.xd[i], (d.xd[i + 1] - d.xd[i]) / span, span, bandwidth);
  }
  return states;
}

std::array<double, 3> prefilter_advance(const std::array<double, 3>& from, double a, double m,
                                        double tau, double w) {
  using State = std::array<double, 3>;
  // The ramp's particular solution at 0 and at tau; the rest h = from - p(0) decays.
  const State p0{a - 3.0 * m / w, m, 0.0}, pt{a + m * (tau - 3.0 / w), m, 0.0};
  const State h{from[0] - p0[0], from[1] - p0[1], from[2] - p0[2]};
  auto k_times = [w](const State& v) {  // K = A + w I
    return State{w * v[0] + v[1], w * v[1] + v[2],
                 -w * w * w * v[0] - 3.0 * w * w * v[1] - 2.0 * w * v[2]};
  };
  const State kh = k_times(h), kkh = k_times(kh);
  const double decay = std::exp(-w * tau);
  State out{};
  for (std::size_t i = 0; i < 3; ++i)
    out[i] = pt[i] + decay * (h[i] + tau * kh[i] + tau * tau / 2.0 * kkh[i]);
  return out;
}

DataReference::DataReference(const DataReferenceParams& p) : p_(p) {
  const ReferenceData& d = *p_.data;
  if (p_.derivatives == DataDerivatives::kColumns && d.xd_dot.size() != d.t.size())
    throw std::invalid_argument("data reference: derivatives = columns without the columns");
  if (p_.derivatives == DataDerivatives::kPrefilter && !p_.states)
    p_.states = std::make_shared<const std::vector<std::array<double, 3>>>(
        prefilter_states(d, p_.bandwidth));
}

Reference<double> DataReference::at(double t) const {
  const ReferenceData& d = *p_.data;
  const bool filtered = p_.derivatives == DataDerivatives::kPrefilter;
  if (!(t > d.t.front())) {  // before the first row (and NaN): at rest there
    if (filtered) return {d.xd[0], 0.0, 0.0};
    return {d.xd[0], d.xd_dot[0], d.xd_ddot[0]};
  }
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(d.t.begin(), d.t.end(), t) - d.t.begin()) - 1;
  const double tau = t - d.t[i];
  if (i + 1 == d.t.size()) {  // after the last row: its values held
    if (!filtered) return {d.xd[i], d.xd_dot[i], d.xd_ddot[i]};
    const auto x = prefilter_advance((*p_.states)[i], d.xd[i], 0.0, tau, p_.bandwidth);
    return {x[0], x[1], x[2]};
  }
  const double span = d.t[i + 1] - d.t[i];
  if (filtered) {
    const auto x = prefilter_advance((*p_.states)[i], d.xd[i], (d.xd[i + 1] - d.xd[i]) / span, tau,
                                     p_.bandwidth);
    return {x[0], x[1], x[2]};
  }
  const double f = tau / span;
  auto lerp = [&](const std::vector<double>& v) { return v[i] + (v[i + 1] - v[i]) * f; };
  return {lerp(d.xd), lerp(d.xd_dot), lerp(d.xd_ddot)};
}

}  // namespace adrcsm::sim
