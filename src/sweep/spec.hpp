// The --grid and --vary arguments of adrcsm sweep, parsed and checked, and the number of
// runs they make. Parsing needs no scenario: fuzz/fuzz_sweep_spec.cpp calls these alone.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace adrcsm::sweep {

/// A --grid or --vary argument that is not of its form, or a sweep with too many runs.
/// what() is one line: "--grid SPEC: why", "--vary SPEC: why" or "more than ... runs ...".
struct BadSpec : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One --grid axis: KEY and its COUNT values from START to STOP, inclusive like linspace
/// (values.front() == START, values.back() == STOP exactly).
struct Axis {
  std::string key;
  std::vector<double> values;
};

/// One --vary key: uniform(a, b) with a < b, or normal(mean a, sd b) with b > 0.
struct Vary {
  std::string key;
  bool normal = false;
  double a = 0, b = 0;
};

/// The whole of `text` as a finite double, or BadSpec "SPEC: WHAT "TEXT" is not a finite
/// number" (a number out of the range of doubles, 1e400, or 1e-400 and 1e-310 that would read
/// as 0 or as a subnormal, "... is out of range; allowed: ...").
double parse_number(const std::string& text, const std::string& what, const std::string& spec);

/// One draw of v from the stream s (sim::SplitMix64): A + (B - A) U or MEAN + SD N.
template <class Stream>
double draw(const Vary& v, Stream& s) {
  return v.normal ? v.a + v.b * s.normal() : v.a + (v.b - v.a) * s.uniform();
}

/// KEY=START:STOP:COUNT with START and STOP finite and COUNT an integer in [1, 1000000].
/// Throws BadSpec.
Axis parse_grid(const std::string& spec);

/// KEY=uniform(A,B) with A < B, or KEY=normal(MEAN,SD) with SD > 0. Throws BadSpec.
Vary parse_vary(const std::string& spec);

/// The runs of a sweep: the product of the --grid axes' sizes (counts, each >= 1) and
/// samples (when > 0), counted with no overflow. Throws BadSpec when it is above
/// kMaxSweepRuns (run.hpp).
long count_runs(const std::vector<long>& counts, long samples);

}  // namespace adrcsm::sweep
