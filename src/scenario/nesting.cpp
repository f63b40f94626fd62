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

// The scan of one text: the depth of every open table, array and dotted key, and the first
// place past kMaxNesting.
class Scanner {
 public:
  Scanner(std::string_view s, std::size_t base) : s_(s), base_(base) {
    if (s_.starts_with("\xEF\xBB\xBF")) i_ = 3;  // a byte order mark, which toml++ skips too
  }

  std::optional<NestingProblem> run() {
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == '\n') {
        ++line_;
        ++i_;
        if (open_.empty()) in_key_ = in_value_ = false;
        continue;
      }
      if (c == ' ' || c == '\t' || c == '\r') {
        ++i_;
        continue;
      }
      if (c == '#') {
        while (i_ < s_.size() && s_[i_] != '\n') ++i_;
        continue;
      }
      if (!in_key_ && !in_value_) {
        if (c == '[') {  // a header, [a.b] or [[a.b]]
          if (const auto p = header()) return p;
          continue;
        }
        start_key();
      }
      if (c == '"' || c == '\'') {
        i_ = skip_string(s_, i_, line_);
        continue;
      }
      if (const auto p = in_key_ ? key_char(c) : value_char(c)) return p;
      ++i_;
    }
    return std::nullopt;
  }

 private:
  struct Open {
    std::size_t depth;
    bool table;  // an inline table (keys inside), else an array
  };

  std::optional<NestingProblem> problem(std::size_t depth) const {
    if (base_ + depth > kMaxNesting) return NestingProblem{line_, kMaxNesting + 1};
    return std::nullopt;
  }

  void start_key() {
    in_key_ = true;
    in_value_ = false;
    segments_ = 1;
  }

  // [a.b] or [[a.b]], from its first '[' to past its last ']'.
  std::optional<NestingProblem> header() {
    i_ += s_.substr(i_, 2) == "[[" ? 2 : 1;
    std::size_t parts = 1;
    while (i_ < s_.size() && s_[i_] != ']' && s_[i_] != '\n') {
      if (s_[i_] == '"' || s_[i_] == '\'') {
        i_ = skip_string(s_, i_, line_);
        continue;
      }
      if (s_[i_] == '.') ++parts;
      ++i_;
    }
    header_ = parts;
    if (const auto p = problem(header_)) return p;
    while (i_ < s_.size() && s_[i_] == ']') ++i_;
    return std::nullopt;
  }

  // A character of a key (outside quotes).
  std::optional<NestingProblem> key_char(char c) {
    if (c == '.') {
      ++segments_;
    } else if (c == '=') {
      in_key_ = false;
      in_value_ = true;
      value_base_ = (open_.empty() ? header_ : open_.back().depth) + segments_ - 1;
      if (const auto p = problem(value_base_)) return p;
    } else if (c == '}' && !open_.empty() && open_.back().table) {
      open_.pop_back();  // {} or a trailing comma
      in_key_ = false;
      in_value_ = true;
      if (!open_.empty() && !open_.back().table) value_base_ = open_.back().depth;
    }
    return std::nullopt;
  }

  // A character of a value (outside quotes): an array or inline table opens or closes.
  std::optional<NestingProblem> value_char(char c) {
    if (c == '[' || c == '{') {
      const std::size_t depth = value_base_ + 1;
      if (const auto p = problem(depth)) return p;
      open_.push_back({depth, c == '{'});
      if (c == '{')
        start_key();
      else
        value_base_ = depth;
    } else if ((c == ']' || c == '}') && !open_.empty()) {
      open_.pop_back();
      if (!open_.empty() && !open_.back().table) value_base_ = open_.back().depth;
    } else if (c == ',' && !open_.empty() && open_.back().table) {
      start_key();
    }
    return std::nullopt;
  }

  std::string_view s_;
  std::size_t base_;
  std::vector<Open> open_;  // the value's open [ and {: never more than kMaxNesting
  std::size_t line_ = 1, i_ = 0;
  std::size_t header_ = 0;      // the depth of the current [table]
  std::size_t segments_ = 0;    // the dotted parts of the key being read
  std::size_t value_base_ = 0;  // the depth of the table or array that holds the next value
  bool in_key_ = false, in_value_ = false;
};

}  // namespace

std::optional<NestingProblem> nesting_problem(std::string_view s, std::size_t base) {
  return Scanner(s, base).run();
}

std::string nesting_message(const std::string& where) {
  return where + ": nested more than " + std::to_string(kMaxNesting) +
         " levels deep; allowed: at most " + std::to_string(kMaxNesting) +
         " levels of tables and arrays (each part of a dotted key or header is one)";
}

}  // namespace adrcsm::scenario
