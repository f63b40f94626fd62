// reaching_time in the loop: a small change of a gain makes a small change of it, where the
// first entry into the tolerance jumps by the luck of one sample (the chattering laws at
// 1 kHz, whose band is about the tolerance).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "run/run.hpp"
#include "scenario/scenario.hpp"
#include "support/scenarios.hpp"

namespace {

struct Times {
  double reaching_time, reaching_level;
  double first_entry;  ///< the first sample with |s| <= the tolerance, NaN if none
};

// One controller with `law` on the nominal sine at 1 kHz for 1 s, reaching tolerance 1e-2.
Times run(const std::string& law) {
  const std::string text = "name = \"r\"\n" + adrcsm_test::kNominalSineTables +
                           "\n[metrics]\nsteady_window = 0.3\nreaching_tolerance = 1e-2\n"
                           "\n[[controller]]\nname = \"L\"\nc1 = 30\nobserver = { type = "
                           "\"model\" }\nlaw = " +
                           law + "\n";
  const auto sc = adrcsm::scenario::load_text(text, "r.toml");
  double first = std::nan("");
  const auto results = adrcsm::run::simulate_scenario(
      sc, nullptr, 1, true, [&](std::size_t, int, const adrcsm::sim::TraceRow& row) {
        if (std::isnan(first) && std::abs(row.s) <= 1e-2) first = row.t;
      });
  const auto& m = results.at(0).channels.at(0).metrics;
  return {m.reaching_time, m.reaching_level, first};
}

// reaching_time over eps = from, from + step, ..., to: the largest |change| per unit of eps,
// and whether the first entry into the tolerance is there at some eps and not at the next,
// or moves by a sample or more.
struct Scan {
  double largest_slope = 0.0;
  bool entry_jumps = false;
};
Scan scan(const std::string& form, double from, double to, double step) {
  Scan out;
  Times last{};
  for (int i = 0; from + i * step <= to + 1e-9; ++i) {
    std::string law = form;
    law.replace(law.find("%E"), 2, std::to_string(from + i * step));
    const Times now = run(law);
    EXPECT_TRUE(std::isfinite(now.reaching_time)) << law;
    if (i > 0) {
      out.largest_slope =
          std::max(out.largest_slope, std::abs(now.reaching_time - last.reaching_time) / step);
      if (std::isnan(now.first_entry) != std::isnan(last.first_entry) ||
          std::abs(now.first_entry - last.first_entry) >= 1e-3)
        out.entry_jumps = true;
    }
    last = now;
  }
  return out;
}

TEST(ReachingTimeInTheLoop, IsLipschitzInEpsilonWhereTheFirstEntryJumps) {
  // CRL and the published BRL at 1 kHz chatter in a band about the tolerance 1e-2 (CRL's is
  // 0.05 to 0.1, BRL's about 0.01): reaching_time is at max(1e-2, 2 x that band). Its change
  // per unit of eps stays under 1 ms on a coarse grid and on one ten times finer, so no
  // jump hides between grid points: a jump of one sample (1 ms) over 0.05 of eps would be
  // 20 ms per unit. The first sample with |s| <= 1e-2 appears, disappears and moves by a
  // sample on the same grids.
  for (const std::string form :
       {"{ type = \"crl\", epsilon = %E }", "{ type = \"brl\", epsilon = %E, a = 0.5 }"}) {
    for (const auto& [from, to, step] :
         std::vector<std::tuple<double, double, double>>{{90.0, 110.0, 0.5}, {99.0, 101.0, 0.05}}) {
      const Scan s = scan(form, from, to, step);
      EXPECT_LT(s.largest_slope, 1e-3) << form << " at step " << step;
      if (step == 0.5) {
        EXPECT_TRUE(s.entry_jumps) << form;
      }
    }
  }
}

}  // namespace
