// adrcsm scenario files: the one error type of reading and validating them.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace adrcsm::scenario {

/// A scenario that cannot be used: one line, FILE:LINE: KEY: what is wrong; allowed: ...
/// `text` with its control characters escaped (\n, \r, \t, \xHH), so that an error that
/// echoes a user's string stays one line. Printable text, backslashes included, is kept.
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
  return out;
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
