#include "nesting.hpp"

#include <vector>

namespace adrcsm::scenario {
namespace {

// The index just past the string that starts at s[i] (a quote: "", '', """ or '''), counting
// the newlines it spans into `line`. A single-line string ends at its line's end as the
// parser would refuse it there.
std::size_t skip_string(std::string_view s, std::size_t i, std::size_t& line) {
  const char q = s[i];
  const std::string_view triple = q == '"' ? "\"\"\"" : "'''";
  const bool multi = s.substr(i, 3) == triple;
  i += multi ? 3 : 1;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\\' && q == '"') {
      if (i + 1 < s.size() && s[i + 1] == '\n') ++line;
      i += 2;
      continue;
    }
    if (c == '\n') {
      if (!multi) return i;
      ++line;
    } else if (c == q) {
      if (!multi) return i + 1;
      if (s.substr(i, 3) == triple) {
        i += 3;
        // Up to two quotes more are the string's own: """a""""" is a"".
        for (int k = 0; k < 2 && i < s.size() && s[i] == q; ++k) ++i;
        return i;
      }
    }
    ++i;
  }
  return i;
}

}  // namespace

std::optional<NestingProblem> nesting_problem(std::string_view s, std::size_t base) {
  struct Open {
    std::size_t depth;
    bool table;  // an inline table (keys inside), else an array
  };
  std::vector<Open> open;  // the value's open [ and {: never more than kMaxNesting
  std::size_t line = 1, i = 0;
  std::size_t header = 0;      // the depth of the current [table]
  std::size_t segments = 0;    // the dotted parts of the key being read
  std::size_t value_base = 0;  // the depth of the table or array that holds the next value
  bool in_key = false, in_value = false;
  const auto problem = [&](std::size_t depth) -> std::optional<NestingProblem> {
    if (base + depth > kMaxNesting) return NestingProblem{line, kMaxNesting + 1};
    return std::nullopt;
  };
  if (s.starts_with("\xEF\xBB\xBF")) i = 3;  // a byte order mark, which toml++ skips too
  const auto start_key = [&] {
    in_key = true;
    in_value = false;
    segments = 1;
  };
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      ++i;
      if (open.empty()) in_key = in_value = false;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
      continue;
    }
    if (c == '#') {
      while (i < s.size() && s[i] != '\n') ++i;
      continue;
    }
    if (!in_key && !in_value) {
      if (c == '[') {  // a header, [a.b] or [[a.b]]
        i += s.substr(i, 2) == "[[" ? 2 : 1;
        std::size_t parts = 1;
        while (i < s.size() && s[i] != ']' && s[i] != '\n') {
          if (s[i] == '"' || s[i] == '\'') {
            i = skip_string(s, i, line);
            continue;
          }
          if (s[i] == '.') ++parts;
          ++i;
        }
        header = parts;
        if (const auto p = problem(header)) return p;
        while (i < s.size() && s[i] == ']') ++i;
        continue;
      }
      start_key();
    }
    if (c == '"' || c == '\'') {
      i = skip_string(s, i, line);
      continue;
    }
    if (in_key) {
      if (c == '.') {
        ++segments;
      } else if (c == '=') {
        in_key = false;
        in_value = true;
        value_base = (open.empty() ? header : open.back().depth) + segments - 1;
        if (const auto p = problem(value_base)) return p;
      } else if (c == '}' && !open.empty() && open.back().table) {
        open.pop_back();  // {} or a trailing comma
        in_key = false;
        in_value = true;
        if (!open.empty() && !open.back().table) value_base = open.back().depth;
      }
      ++i;
      continue;
    }
    if (c == '[' || c == '{') {
      const std::size_t depth = value_base + 1;
      if (const auto p = problem(depth)) return p;
      open.push_back({depth, c == '{'});
      ++i;
      if (c == '{')
        start_key();
      else
        value_base = depth;
      continue;
    }
    if ((c == ']' || c == '}') && !open.empty()) {
      open.pop_back();
      if (!open.empty() && !open.back().table) value_base = open.back().depth;
    } else if (c == ',' && !open.empty() && open.back().table) {
      start_key();
    }
    ++i;
  }
  return std::nullopt;
}

std::string nesting_message(const std::string& where) {
  return where + ": nested more than " + std::to_string(kMaxNesting) +
         " levels deep; allowed: at most " + std::to_string(kMaxNesting) +
         " levels of tables and arrays (each part of a dotted key or header is one)";
}

}  // namespace adrcsm::scenario
