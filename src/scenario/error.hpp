// adrcsm scenario files: the one error type of reading and validating them.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace adrcsm::scenario {

/// `text` with every run of more than kLongRun characters without a space shortened to its
/// first 240 and last 60 bytes around "...[N bytes]...": an error that echoes a 4 MB key or
/// value stays readable. Cuts fall between UTF-8 characters.
inline std::string shortened(const std::string& text) {
  constexpr std::size_t kLongRun = 1024, kHead = 240, kTail = 60;
  std::string out;
  const auto boundary = [&](std::size_t i) {  // back to the start of a UTF-8 character
    while (i > 0 && (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) --i;
    return i;
  };
  for (std::size_t i = 0; i < text.size();) {
    std::size_t end = text.find(' ', i);
    if (end == std::string::npos) end = text.size();
    if (end - i <= kLongRun) {
      out.append(text, i, end - i);
    } else {
      // At a character's start inside the run; a run with none there (continuation bytes
      // alone, no UTF-8) is cut at the bytes themselves.
      const auto cut = [&](std::size_t at) {
        const std::size_t b = boundary(at);
        return b > i ? b : at;
      };
      const std::size_t head = cut(i + kHead), tail = std::max(cut(end - kTail), head);
      out.append(text, i, head - i);
      out += "...[";
      out += std::to_string(end - i);
      out += " bytes]...";
      out.append(text, tail, end - tail);
    }
    if (end < text.size()) out += ' ';
    i = end + 1;
  }
  return out;
}

/// A scenario that cannot be used: one line, FILE:LINE: KEY: what is wrong; allowed: ...
/// `text` with its control characters escaped (\n, \r, \t, \xHH), so that an error that
/// echoes a user's string stays one line, and shortened(). Printable text, backslashes
/// included, is kept.
inline std::string one_line(const std::string& text) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += ch;
    }
  }
  return shortened(out);
}

/// One error a line when a file has several.
struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
  ScenarioError(const std::string& what, std::vector<std::string> unknown)
      : std::runtime_error(what), unknown_keys(std::move(unknown)) {}
  /// The keys among the errors that name no key of the schema (unknown key, no such
  /// controller): a sweep refuses those before any run, whatever the value.
  std::vector<std::string> unknown_keys;
};

}  // namespace adrcsm::scenario
