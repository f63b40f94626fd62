// libFuzzer harness: the --grid and --vary parsers of adrcsm sweep and its run count
// (src/sweep/spec.hpp), and the --free, --objective, --constraint and --statistic parsers
// of adrcsm tune (src/tune/spec.hpp), called directly: no scenario, no file.
//
// The input is lines "--grid SPEC", "--vary SPEC", "--samples N", "--free SPEC",
// "--objective TEXT", "--constraint TEXT" and "--statistic TEXT"; other lines are ignored.
// What tune's parsers accept is checked too:
//  - a free KEY=LO:HI has LO < HI, both finite, a log scale only for LO > 0, value_at(0) ==
//    LO and value_at(1) == HI exactly, values in [LO, HI] monotone in u, and unit_of back
//    in [0, 1];
//  - an objective or a constraint evaluates (any double) at the metric names set to a few
//    values, and names only metric names;
//  - a statistic is mean, p95 or max. Each SPEC goes through sweep::parse_grid or
//  sweep::parse_vary, and what they accept
// is checked against the spec's own text, read back here independently (strtod):
//  - a grid KEY=START:STOP:COUNT has COUNT values, all finite, the first == START, the
//    last == STOP, monotone from one to the other, and a key of the allowed characters;
//  - a vary KEY=uniform(A,B) has A < B, KEY=normal(MEAN,SD) has SD > 0, both finite;
// (a grid of COUNT above 10 000 is skipped: too slow to build for every input; the unit
// tests have them), then sweep::count_runs of the accepted grids' COUNTs and --samples either
// returns their exact product (computed here in 128 bits) when it is at most kMaxSweepRuns, or
// throws BadSpec when it is above. BadSpec is the only exception the three document; anything else
// escaping, a broken invariant (abort), a crash or a sanitizer report is a finding.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "sweep/spec.hpp"
#include "sweep/sweep.hpp"
#include "tune/spec.hpp"

namespace {

constexpr double kMaxCount = 10000;

void check(bool ok) {
  if (!ok) std::abort();
}

bool key_ok(const std::string& key) {
  return !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '-' || c == '[' || c == ']';
  });
}

double read(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

void check_grid(const std::string& spec, const adrcsm::sweep::Axis& axis) {
  // KEY=START:STOP:COUNT, as accepted: KEY has no '=' or ':', the three fields no ':'.
  const auto eq = spec.find('=');
  check(eq != std::string::npos && axis.key == spec.substr(0, eq) && key_ok(axis.key));
  const auto c1 = spec.find(':', eq), c2 = spec.find(':', c1 + 1);
  check(c1 != std::string::npos && c2 != std::string::npos);
  const double start = read(spec.substr(eq + 1, c1 - eq - 1));
  const double stop = read(spec.substr(c1 + 1, c2 - c1 - 1));
  const double count = read(spec.substr(c2 + 1));
  const std::vector<double>& v = axis.values;
  check(static_cast<double>(v.size()) == count && count >= 1 && count <= 1e6);
  check(v.front() == start && v.back() == stop);
  for (std::size_t i = 0; i < v.size(); ++i) {
    check(std::isfinite(v[i]));
    if (i > 0) check(start <= stop ? v[i - 1] <= v[i] : v[i - 1] >= v[i]);
  }
}

void check_vary(const std::string& spec, const adrcsm::sweep::Vary& vary) {
  const auto eq = spec.find('=');
  check(eq != std::string::npos && vary.key == spec.substr(0, eq) && key_ok(vary.key));
  check(vary.normal == (spec.compare(eq + 1, 7, "normal(") == 0));
  const auto open = spec.find('(', eq), comma = spec.find(',', open);
  check(open != std::string::npos && comma != std::string::npos);
  check(vary.a == read(spec.substr(open + 1, comma - open - 1)));
  check(vary.b == read(spec.substr(comma + 1, spec.size() - comma - 2)));
  check(std::isfinite(vary.a) && std::isfinite(vary.b));
  check(vary.normal ? vary.b > 0 : vary.a < vary.b);
}

void check_free(const adrcsm::tune::FreeKey& k) {
  check(std::isfinite(k.lo) && std::isfinite(k.hi) && k.lo < k.hi && key_ok(k.key));
  check(!k.log || k.lo > 0);
  check(k.value_at(0.0) == k.lo && k.value_at(1.0) == k.hi);
  double last = k.lo;
  for (int i = 0; i <= 16; ++i) {
    const double v = k.value_at(i / 16.0);
    check(std::isfinite(v) && v >= k.lo && v <= k.hi && v >= last);
    const double u = k.unit_of(v);
    check(u >= 0 && u <= 1);
    last = v;
  }
}

// The metric names of a plant of one channel and of two: a formula is parsed for both.
const std::vector<std::vector<std::string>>& name_sets() {
  static const std::vector<std::vector<std::string>> sets = {
      adrcsm::tune::formula_names({""}), adrcsm::tune::formula_names({"joint4", "joint5"})};
  return sets;
}

void check_names(const std::vector<std::string>& used, const std::vector<std::string>& names) {
  for (const auto& n : used) check(std::find(names.begin(), names.end(), n) != names.end());
}

void tune_line(const std::string& line) {
  using namespace adrcsm::tune;
  using namespace adrcsm::sweep;
  try {
    if (line.rfind("--free ", 0) == 0) {
      check_free(parse_free(line.substr(7)));
    } else if (line.rfind("--statistic ", 0) == 0) {
      const std::string text = line.substr(12);
      const Statistic s = parse_statistic(text);
      check(text == statistic_key(s));
    } else if (line.rfind("--objective ", 0) == 0 || line.rfind("--constraint ", 0) == 0) {
      const bool objective = line[2] == 'o';
      const std::string text = line.substr(objective ? 12 : 13);
      for (const auto& names : name_sets()) {
        std::optional<Formula> f;
        std::optional<Constraint> c;
        if (objective) {
          f.emplace(parse_objective(text, names));
          check_names(f->used(), names);
        } else {
          c.emplace(parse_constraint(text, names));
          check_names(c->lhs.used(), names);
          check_names(c->rhs.used(), names);
        }
        for (const double v : {0.0, 1.0, -2.5, 1e300}) {
          const std::vector<double> values(names.size(), v);
          (void)(f ? (*f)(values) : c->g(values));
        }
      }
    }
  } catch (const adrcsm::sweep::BadSpec&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<long> counts;
  long samples = 0;
  for (const std::string& line : adrcsm_fuzz::lines(adrcsm_fuzz::as_text(data, size))) {
    if (line.rfind("--grid ", 0) == 0) {
      const std::string spec = line.substr(7);
      // A grid of up to a million values takes milliseconds to build and check, and inputs
      // with one were most of the time: a COUNT above kMaxCount (as strtod reads the text
      // after the last ':') is not parsed. count_runs still sees products past the limit:
      // many smaller axes reach every product.
      const auto colon = spec.rfind(':');
      if (colon != std::string::npos && !(read(spec.substr(colon + 1)) <= kMaxCount)) continue;
      try {
        const adrcsm::sweep::Axis axis = adrcsm::sweep::parse_grid(spec);
        check_grid(spec, axis);
        counts.push_back(static_cast<long>(axis.values.size()));
      } catch (const adrcsm::sweep::BadSpec&) {
      }
    } else if (line.rfind("--vary ", 0) == 0) {
      const std::string spec = line.substr(7);
      try {
        check_vary(spec, adrcsm::sweep::parse_vary(spec));
      } catch (const adrcsm::sweep::BadSpec&) {
      }
    } else if (line.rfind("--samples ", 0) == 0) {
      samples = std::strtol(line.c_str() + 10, nullptr, 10);
    } else {
      tune_line(line);
    }
  }
  // The exact product, saturated far above the limit.
  __int128 product = 1;
  for (const long n : counts) product = std::min<__int128>(product * n, __int128(1) << 80);
  if (samples > 0)
    product = samples > (1L << 40) ? __int128(1) << 80
                                   : std::min<__int128>(product * samples, __int128(1) << 80);
  try {
    const long total = adrcsm::sweep::count_runs(counts, samples);
    check(product <= adrcsm::sweep::kMaxSweepRuns && total == static_cast<long>(product));
  } catch (const adrcsm::sweep::BadSpec&) {
    check(product > adrcsm::sweep::kMaxSweepRuns);
  }
  return 0;
}
