// The adrcsm command's shared flags and checks (flags.hpp).
#include "flags.hpp"

#include <charconv>
#include <cstdio>

#include "report/mat.hpp"
#include "scenario/sanity.hpp"

namespace adrcsm::cli {

const CLI::Validator kDoubleRange(
    [](std::string& text) {
      const std::string range = scenario::range_problem(text);
      return range.empty() ? range : text + range;
    },
    "", "DOUBLE_RANGE");

// Prints the scenario's sampling warnings (errors under --strict); false when strict and any.
bool sampling_ok(const std::string& file, const scenario::Scenario& sc, bool strict) {
  const auto warnings = scenario::sampling_warnings(sc);
  for (const auto& w : warnings)
    std::fprintf(stderr, "%s: %s: %s: %s\n", file.c_str(), strict ? "error" : "warning",
                 w.key.c_str(), w.text.c_str());
  return !(strict && !warnings.empty());
}

// --seed: CLI11 would wrap -1 and saturate 2^64 into a uint64_t without a word.
bool parse_seed(const char* command, const std::string& text, std::uint64_t& seed) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  std::uint64_t value = 0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (text.empty() || text[0] == '-' || text[0] == '+' || ec != std::errc() || ptr != end) {
    std::fprintf(stderr, "%s: --seed %s: expected an integer in [0, 18446744073709551615]\n",
                 command, scenario::one_line(text).c_str());
    return false;
  }
  seed = value;
  return true;
}

// --format: "csv", "mat" or both, comma-separated; false (with the error printed) otherwise.
bool trace_formats(const std::string& text, run::RunOptions& opt) {
  opt.csv = opt.mat = false;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string f = text.substr(start, end - start);
    if (f == "csv") {
      opt.csv = true;
    } else if (f == "mat") {
      opt.mat = true;
    } else {
      std::fprintf(stderr, "run: --format %s: expected csv, mat or csv,mat\n",
                   scenario::one_line(text).c_str());
      return false;
    }
    start = end + 1;
  }
  if (opt.mat && !report::mat_available()) {
    std::fprintf(stderr,
                 "run: --format mat: this adrcsm was built without .mat output "
                 "(configure with -DADRCSM_WITH_MATLAB=ON and libmatio)\n");
    return false;
  }
  return true;
}

}  // namespace adrcsm::cli
