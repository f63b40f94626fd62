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

/// A list_field's value: an array of 1 to `max` numbers (or expressions, where accepted).
std::vector<double> Reader::list(const std::string& key, std::size_t max) {
  const toml::node* n = find(key);
  const std::string allowed = list_kind(max);
  if (!n) missing(key, allowed);
  return list_value(*n, key, max, allowed, "");
}

/// A list_field's matrix: an array of 1 to `max` rows, each an array of 1 to `max` numbers
/// (or expressions); the rows are not checked against each other here.
std::vector<std::vector<double>> Reader::matrix(const std::string& key, std::size_t max) {
  const toml::node* n = find(key);
  const std::string allowed =
      "an array of 1 to " + std::to_string(max) + " rows, each " + list_kind(max);
  if (!n) missing(key, allowed);
  const toml::array* a = n->as_array();
  if (!a || a->empty() || a->size() > max)
    fail(n, key, "expected " + allowed + ", got " + size_text(*n));
  std::vector<std::vector<double>> out;
  for (std::size_t i = 0; i < a->size(); ++i)
    out.push_back(
        list_value(*a->get(i), key, max, list_kind(max), "row " + std::to_string(i + 1) + ": "));
  return out;
}

// "an array of 1 to 6 numbers (or strings: ...)".
std::string Reader::list_kind(std::size_t max) const {
  return "an array of 1 to " + std::to_string(max) + " numbers" +
         (parameters_ ? " (or strings: expressions in pi and the [plant.parameters])" : "");
}

// "3 entries", or the node's type where it is no array.
std::string Reader::size_text(const toml::node& n) {
  const toml::array* a = n.as_array();
  return a ? std::to_string(a->size()) + (a->size() == 1 ? " entry" : " entries") : type_name(n);
}

// The finite numbers of the array n (1 to max of them); `what` ("row 2: ") starts errors.
std::vector<double> Reader::list_value(const toml::node& n, const std::string& key, std::size_t max,
                                       const std::string& allowed, const std::string& what) {
  const toml::array* a = n.as_array();
  if (!a || a->empty() || a->size() > max)
    fail(&n, key, what + "expected " + allowed + ", got " + size_text(n));
  std::vector<double> out;
  for (const auto& e : *a) out.push_back(number_value(e, key, Domain::kFinite, allowed));
  return out;
}

std::string Reader::suggest(const std::string& word, const std::vector<std::string>& options) {
  // An abbreviation (eps for epsilon) first: the one key it begins; none where it begins
  // several (re: reaching-time and reproduce), whatever is near in edits.
  if (word.size() >= 2) {
    std::string begun;
    int count = 0;
    for (const auto& o : options)
      if (o.size() > word.size() && o.compare(0, word.size(), word) == 0) begun = o, ++count;
    if (count == 1) return begun;
    if (count > 1) return "";
  }
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& o : options) {
    const std::size_t d = edit_distance(word, o);
    if (d < best_d) best_d = d, best = o;
  }
  return best_d <= std::max<std::size_t>(2, word.size() / 3) ? best : "";
}

std::string Reader::type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date or time";
  }
}

}  // namespace adrcsm::scenario
