#include "sweep/spec.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <regex>

#include "sweep/sweep.hpp"

namespace adrcsm::sweep {

double parse_number(const std::string& text, const std::string& what, const std::string& spec) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  const bool whole = end != begin && end == begin + text.size();
  if (whole && errno == ERANGE)
    throw BadSpec(spec + ": " + what + " \"" + text +
                  "\" is out of range; allowed: 0 or a number of magnitude from "
                  "2.2250738585072014e-308 to 1.7976931348623157e+308 (subnormals are rejected)");
  if (!whole || !std::isfinite(v))
    throw BadSpec(spec + ": " + what + " \"" + text + "\" is not a finite number");
  return v;
}

// KEY=START:STOP:COUNT, inclusive like linspace; COUNT an integer in [1, 1000000].
Axis parse_grid(const std::string& spec) {
  const std::string where = "--grid " + spec;
  static const std::regex form(R"(^([A-Za-z0-9_.\-\[\]]+)=([^:]+):([^:]+):([^:]+)$)");
  std::smatch m;
  if (!std::regex_match(spec, m, form))
    throw BadSpec(where +
                  ": expected KEY=START:STOP:COUNT, e.g. controller.BRL.law.epsilon=10:100:10");
  Axis axis{m[1], {}};
  const double start = parse_number(m[2], "START", where);
  const double stop = parse_number(m[3], "STOP", where);
  const double count = parse_number(m[4], "COUNT", where);
  if (count < 1 || count > 1e6 || count != std::floor(count))
    throw BadSpec(where + ": COUNT = " + std::string(m[4]) + " must be an integer in [1, 1000000]");
  const long n = static_cast<long>(count);
  if (n == 1 && start != stop) throw BadSpec(where + ": COUNT = 1 needs START = STOP");
  // The linspace START + (STOP - START) i / (COUNT - 1), unless that overflows on the way:
  // STOP - START for ends of opposite signs near the largest double (-1e308 to 1e308 gave
  // inf and nan), (STOP - START) i for a large span and COUNT (0 to -1.7e308 in 1000 gave
  // -inf from the third value on). There: START + (STOP - START) (i / (COUNT - 1)), or the
  // weighted sum, whose terms cannot overflow.
  const double span = stop - start;
  const bool plain = std::isfinite(span * static_cast<double>(n - 1));
  axis.values.reserve(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    const double f = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
    axis.values.push_back(n == 1 ? start
                          : plain
                              ? start + span * static_cast<double>(i) / static_cast<double>(n - 1)
                          : std::isfinite(span) ? start + span * f
                                                : start * (1.0 - f) + stop * f);
  }
  axis.values.back() = stop;  // exactly the given end point, whatever the rounding
  return axis;
}

// KEY=uniform(A,B) with A < B, or KEY=normal(MEAN,SD) with SD > 0.
Vary parse_vary(const std::string& spec) {
  const std::string where = "--vary " + spec;
  static const std::regex form(
      R"(^([A-Za-z0-9_.\-\[\]]+)=(uniform|normal)\(([^,()]+),([^,()]+)\)$)");
  std::smatch m;
  if (!std::regex_match(spec, m, form))
    throw BadSpec(where + ": expected KEY=uniform(A,B) or KEY=normal(MEAN,SD)");
  Vary v{m[1], m[2] == "normal", parse_number(m[3], "first argument", where),
         parse_number(m[4], "second argument", where)};
  if (!v.normal && !(v.a < v.b)) throw BadSpec(where + ": uniform(A,B) needs A < B");
  if (v.normal && !(v.b > 0)) throw BadSpec(where + ": normal(MEAN,SD) needs SD > 0");
  return v;
}

// Every grid point (first axis slowest) times the Monte Carlo draws, counted so that no
// product can overflow: each factor is at most kMaxSweepRuns and the running total stays at
// most kMaxSweepRuns.
long count_runs(const std::vector<long>& counts, long samples) {
  std::vector<long> factors = counts;
  if (samples > 0) factors.push_back(samples);
  long total = 1;
  for (const long n : factors) {
    if (n > kMaxSweepRuns / total) {
      std::string product;
      for (std::size_t f = 0; f < factors.size(); ++f) {
        if (f == 8 && factors.size() > 9) {
          product += " x ... (" + std::to_string(factors.size()) + " factors)";
          break;
        }
        product += (f ? " x " : "") + std::to_string(factors[f]);
      }
      throw BadSpec("more than " + std::to_string(kMaxSweepRuns) + " runs (" + product +
                    ": the --grid COUNTs" + (samples > 0 ? " and --samples" : "") +
                    "), the limit of one sweep");
    }
    total *= n;
  }
  return total;
}

}  // namespace adrcsm::sweep
