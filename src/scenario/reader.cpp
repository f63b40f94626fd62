#include "reader.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace adrcsm::scenario {

std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string range_problem(const std::string& text) {
  std::string digits;
  for (const char c : text)
    if (c != '_') digits += c;
  const char* begin = digits.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || end != begin + digits.size() || errno != ERANGE) return "";
  if (std::isinf(v))
    return " is out of range; allowed: a number of magnitude at most 1.7976931348623157e+308";
  if (v != 0.0) return "";  // a subnormal
  return " is out of range; allowed: 0 or a number of magnitude at least 4.9406564584124654e-324 "
         "(it would read as 0)";
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string join(const std::vector<std::string>& items, const char* sep) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

void Diagnostics::raise(const std::string& file) const {
  if (lines_.empty()) return;
  std::string text;
  const std::size_t shown = std::min(lines_.size(), kMaxShown);
  for (std::size_t i = 0; i < shown; ++i) text += (i ? "\n" : "") + lines_[i];
  if (lines_.size() > shown)
    text += "\n" + file + ": " + std::to_string(lines_.size() - shown) + " more errors not shown";
  throw ScenarioError(text, unknown_);
}

std::string where(const toml::source_region& src, const std::string& file) {
  const std::string path = src.path ? *src.path : file;
  if (path.rfind("--set", 0) == 0) return path;
  return path + ":" + std::to_string(src.begin.line);
}

}  // namespace adrcsm::scenario
