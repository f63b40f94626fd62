// libFuzzer harness: the --set, --grid and --vary arguments of adrcsm run and sweep.
//
// The input is lines "--set KEY=VALUE", "--grid SPEC", "--vary SPEC", "--samples N",
// "--seed N" and "--trace-run N"; other lines are ignored. Then
//  1. every --set goes through scenario::apply_override (src/scenario/overrides.hpp) on a
//     parsed closed-loop scenario, and through scenario::ScenarioFile::load of that
//     scenario's file (read once) with the --set list, which validates the result;
//  2. when there is a --grid or --vary: sweep::run (src/sweep/sweep.hpp) with the lot on a
//     [reaching] scenario. sweep parses them, counts the runs and loads the scenario, then
//     stops (sweep runs closed loops only) before any simulation or output: zero runs.
//     fuzz_sweep_spec fuzzes the grid and vary parsers alone, faster.
// sweep's run list can have 10 million runs by design; to keep one input fast the harness
// calls it only when the COUNTs of the --grid arguments (read back with strtod) multiply to
// at most kMaxRuns. apply_override and load document ScenarioError; sweep returns an exit
// code. Anything else escaping, a crash or a sanitizer report is a finding.
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "run/run.hpp"
#include "scenario/overrides.hpp"
#include "scenario/scenario.hpp"
#include "support/scenarios.hpp"
#include "sweep/sweep.hpp"

namespace {

constexpr double kMaxRuns = 256;

// The closed-loop scenario: two controllers (BRL with a RESO, CRL) on the paper's unmatched
// plant, tests/support/scenarios.hpp's kUnmatchedPair.
const std::string& kClosedLoop = adrcsm_test::kUnmatchedPair;

constexpr const char* kReaching = R"(name = "fuzz-reaching"
[reaching]
s0 = 6.0
duration = 1.0
sample_time = 0.01
laws = [{ name = "BRL", type = "brl", epsilon = 5.0, a = 0.5 }]
)";

bool starts_with(const std::string& s, const char* prefix, std::string* rest) {
  const std::string p(prefix);
  if (s.compare(0, p.size(), p) != 0) return false;
  *rest = s.substr(p.size());
  return true;
}

long small_integer(const std::string& text, long lo, long hi) {
  const long v = std::strtol(text.c_str(), nullptr, 10);
  return std::clamp(v, lo, hi);
}

// The product of the grids' COUNTs as the harness reads them (sweep rejects what strtod
// misreads, so this only has to bound the accepted ones).
double grid_runs(const std::vector<std::string>& grids) {
  double runs = 1;
  for (const auto& g : grids) {
    const auto colon = g.rfind(':');
    const double count =
        colon == std::string::npos ? 1 : std::strtod(g.c_str() + colon + 1, nullptr);
    if (std::isfinite(count) && count > 1) runs *= count;
  }
  return runs;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = adrcsm_fuzz::as_text(data, size);
  if (adrcsm_fuzz::has_toml_whitespace_gap(text)) return -1;  // known finding 2
  static const auto closed_loop = adrcsm_fuzz::write_scratch("closed-loop.toml", kClosedLoop);
  static const auto reaching = adrcsm_fuzz::write_scratch("reaching.toml", kReaching);
  static const toml::table closed_loop_table = toml::parse(kClosedLoop);
  static const adrcsm::scenario::ScenarioFile closed_loop_file(closed_loop);

  adrcsm::sweep::SweepOptions opt;
  opt.scenario = reaching;
  opt.out_dir = adrcsm_fuzz::scratch_dir() / "sweep-out";
  opt.figures = false;
  opt.quiet = true;
  for (const std::string& line : adrcsm_fuzz::lines(text)) {
    std::string rest;
    if (starts_with(line, "--set ", &rest))
      opt.sets.push_back(rest);
    else if (starts_with(line, "--grid ", &rest))
      opt.grids.push_back(rest);
    else if (starts_with(line, "--vary ", &rest))
      opt.varies.push_back(rest);
    else if (starts_with(line, "--samples ", &rest))
      opt.samples = small_integer(rest, -1, 4);
    else if (starts_with(line, "--seed ", &rest))
      opt.seed = std::strtoull(rest.c_str(), nullptr, 10);
    else if (starts_with(line, "--trace-run ", &rest))
      opt.trace_run = small_integer(rest, -1, 4);
  }

  toml::table root = closed_loop_table;
  try {
    for (const auto& s : opt.sets) adrcsm::scenario::apply_override(root, s);
  } catch (const adrcsm::scenario::ScenarioError&) {
  }
  try {
    (void)closed_loop_file.load(opt.sets);
  } catch (const adrcsm::scenario::ScenarioError&) {
  }
  if ((!opt.grids.empty() || !opt.varies.empty()) &&
      grid_runs(opt.grids) * static_cast<double>(std::max(1L, opt.samples)) <= kMaxRuns) {
    const int code = adrcsm::sweep::run(opt).exit_code();
    if (code != 2) std::abort();  // a [reaching] scenario: sweep must refuse before any run
  }
  return 0;
}
