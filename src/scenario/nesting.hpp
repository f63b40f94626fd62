// adrcsm scenario files: how deep a scenario may nest.
//
// Every reader of a scenario (the TOML text, a --set key, a MATLAB struct or cell, a Python
// dict) refuses more than kMaxNesting levels before it recurses, so no input can overflow the
// stack of the command, Python or Octave. 64 levels is far above any scenario's: the deepest
// path of the schema, controller[i].observer.type, is 3 tables and an array deep.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace adrcsm::scenario {

inline constexpr std::size_t kMaxNesting = 64;

/// Where a TOML text first nests deeper than kMaxNesting: its line (from 1) and the depth
/// reached there (kMaxNesting + 1).
struct NestingProblem {
  std::size_t line = 0;
  std::size_t depth = 0;
};

/// Scans TOML text, without parsing it, for the depth of its tables and arrays: a table
/// header [a.b.c] is 3 deep, a key a.b = [ [ 1 ] ] under it reaches 3 + 1 + 2, an inline
/// table and its dotted keys count as tables. `base` is the depth the text starts at (a --set
/// value's: its key's parts). Strings and comments are skipped as TOML reads them. Linear in
/// the text's length and recursion-free; text that is no TOML gets no problem here (the
/// parser reports it), and a scenario toml++ reads within the limit is never refused.
std::optional<NestingProblem> nesting_problem(std::string_view text, std::size_t base = 0);

/// The error of a problem: "WHERE: nested more than 64 levels deep (...); allowed: ...".
std::string nesting_message(const std::string& where);

}  // namespace adrcsm::scenario
