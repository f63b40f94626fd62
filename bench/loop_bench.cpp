// adrcsm benchmarks: closed-loop throughput on the paper's unmatched plant.
//
//   loop/fused       (c) the equations fused by hand into one loop (loop_common.hpp)
//   loop/library     (a) adrcsm::sim::simulate + PaperPlant(kUnmatched) + make_controller
//   loop/expression  (b) the same with ExpressionPlant (muParser): g = sin(x1),
//                        h = 10*sin(0.5*x1)+cos(x2), g_dot = cos(x1)*(x2+sin(x1))
//   loop/diag-lean-plant  diagnostic, no target: (a) with a benchmark-local Plant of the
//                        same equations whose sample() skips the true e3 (which the RESO
//                        never reads) and whose derivative() makes no virtual g/h calls;
//                        it separates the plant's share of (a)'s overhead from simulate's
//
// BRL (c1 = 10, eps = 30, a = 0.5) + RESO (w0 = 10), xd = sin(t), T = 1 ms, one RK4 step a
// period, 10 s = 10000 samples. One benchmark iteration is one whole run; the counter
// samples/s is the throughput. Before timing, the program checks that (a), (b), (c) and
// the diagnostic end with the same e1 to 1e-9 and aborts with a message if not. At the end it
// prints the library/fused and expression/fused time ratios against the targets
// (1.25x and 2x; docs/performance.md says why 1.25x), from the fastest repetition of each
// (and from the median).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "loop_common.hpp"

namespace {

using adrcsm::bench::LoopResult;

// The unmatched plant as a user would write a Plant for the simulator when only the
// sensors matter: y and y' = x2 + sin(x1); e3 left NaN (the RESO does not read it).
class LeanUnmatchedPlant final : public adrcsm::sim::Plant {
 public:
  int channels() const override { return 1; }
  std::string channel_name(int) const override { return ""; }
  std::size_t state_size() const override { return 2; }
  std::vector<double> initial_state() const override { return {0.0, 0.0}; }
  double nominal_b(int) const override { return adrcsm::bench::kB; }
  void derivative(double, std::span<const double> x, std::span<const double> u,
                  std::span<double> dx) const override {
    dx[0] = x[1] + std::sin(x[0]);
    dx[1] = 10.0 * std::sin(0.5 * x[0]) + std::cos(x[1]) + adrcsm::bench::kB * u[0];
  }
  adrcsm::sim::ChannelSample sample(int, double, std::span<const double> x,
                                    std::span<const double>) override {
    adrcsm::sim::ChannelSample out;
    out.x1 = out.y = x[0];
    out.x2 = x[1];
    out.x1_dot = out.y_dot = x[1] + std::sin(x[0]);
    return out;
  }
};

void set_counters(benchmark::State& state, const LoopResult& last) {
  state.counters["samples/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(adrcsm::bench::kSamples),
      benchmark::Counter::kIsRate);
  state.counters["ns/sample"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(adrcsm::bench::kSamples),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  if (last.samples != adrcsm::bench::kSamples) state.SkipWithError("the run stopped early");
}

void BM_Fused(benchmark::State& state) {
  LoopResult r;
  for (auto _ : state) {
    r = adrcsm::bench::run_fused();
    benchmark::DoNotOptimize(r.sum_abs_e1);
    benchmark::DoNotOptimize(r.final_e1);
  }
  set_counters(state, r);
}

enum class PlantKind { kPaper, kExpression, kLean };

std::unique_ptr<adrcsm::sim::Plant> make_plant(PlantKind kind) {
  switch (kind) {
    case PlantKind::kExpression:
      return adrcsm::bench::make_expression_plant();
    case PlantKind::kLean:
      return std::make_unique<LeanUnmatchedPlant>();
    case PlantKind::kPaper:
      break;
  }
  return adrcsm::bench::make_paper_plant();
}

void BM_Library(benchmark::State& state, PlantKind kind) {
  const auto plant = make_plant(kind);
  const auto ctl = adrcsm::bench::make_brl_reso_controller();
  const adrcsm::sim::SineReference ref(1.0, 1.0, 0.0, 0.0);
  const adrcsm::sim::SimConfig cfg = adrcsm::bench::loop_config();
  LoopResult r;
  for (auto _ : state) {
    r = adrcsm::bench::run_library(*plant, *ctl, ref, cfg);
    benchmark::DoNotOptimize(r.sum_abs_e1);
    benchmark::DoNotOptimize(r.final_e1);
  }
  set_counters(state, r);
}

// Prints as the console reporter does, keeps each benchmark's per-repetition times (or,
// with --benchmark_display_aggregates_only, the "min" and "median" aggregates), and at the
// end prints the ratios to loop/fused. The verdict uses the fastest repetition of each:
// on a shared machine other work only ever adds time, so the minimum is the estimate of
// the loop's own cost least disturbed by it; the median is printed beside it.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_Defaults : OO_Tabular) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      const std::string name = run.run_name.function_name;
      if (run.run_type == Run::RT_Iteration) {
        times_[name].push_back(run.GetAdjustedRealTime());
      } else if (run.aggregate_name == "median" || run.aggregate_name == "min") {
        aggregates_[name + "/" + run.aggregate_name] = run.GetAdjustedRealTime();
      }
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    const double fused_min = minimum("loop/fused"), fused_med = median("loop/fused");
    if (!(fused_min > 0.0)) return;
    std::printf(
        "\nratios to loop/fused, real time per run: fastest repetition [median of the "
        "repetitions]\n");
    struct Target {
      const char* name;
      double limit;  // 0: diagnostic, no target
    };
    for (const Target& t : {Target{"loop/library", 1.25}, Target{"loop/expression", 2.0},
                            Target{"loop/diag-lean-plant", 0.0}}) {
      const double mn = minimum(t.name);
      if (!(mn > 0.0)) continue;
      const double ratio = mn / fused_min;
      const double ratio_med = median(t.name) / fused_med;
      std::printf("  %-20s %6.3fx  [%6.3fx]  ", t.name, ratio, ratio_med);
      if (t.limit == 0.0) {
        std::printf("diagnostic, no target\n");
      } else if (ratio <= t.limit) {
        std::printf("target <= %.2fx: met (by a margin of %.1f%%)%s\n", t.limit,
                    100.0 * (1.0 - ratio / t.limit),
                    ratio_med > t.limit ? "; the median misses it" : "");
      } else {
        std::printf("target <= %.2fx: MISSED by %.1f%%\n", t.limit,
                    100.0 * (ratio / t.limit - 1.0));
      }
    }
  }

 private:
  double median(const std::string& name) const {
    if (auto it = times_.find(name); it != times_.end() && !it->second.empty()) {
      std::vector<double> v = it->second;
      std::sort(v.begin(), v.end());
      const std::size_t n = v.size();
      return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    }
    if (auto it = aggregates_.find(name + "/median"); it != aggregates_.end()) return it->second;
    return 0.0;
  }
  double minimum(const std::string& name) const {
    if (auto it = times_.find(name); it != times_.end() && !it->second.empty())
      return *std::min_element(it->second.begin(), it->second.end());
    if (auto it = aggregates_.find(name + "/min"); it != aggregates_.end()) return it->second;
    return median(name);
  }

  std::map<std::string, std::vector<double>> times_;
  std::map<std::string, double> aggregates_;
};

double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

// (a), (b), (c) and the lean-plant diagnostic must be the same computation.
void check_agreement() {
  const auto paper = adrcsm::bench::make_paper_plant();
  const auto expr = adrcsm::bench::make_expression_plant();
  const auto lean = make_plant(PlantKind::kLean);
  const auto ctl = adrcsm::bench::make_brl_reso_controller();
  const adrcsm::sim::SineReference ref(1.0, 1.0, 0.0, 0.0);
  const adrcsm::sim::SimConfig cfg = adrcsm::bench::loop_config();
  const LoopResult a = adrcsm::bench::run_library(*paper, *ctl, ref, cfg);
  const LoopResult b = adrcsm::bench::run_library(*expr, *ctl, ref, cfg);
  const LoopResult c = adrcsm::bench::run_fused();
  const LoopResult d = adrcsm::bench::run_library(*lean, *ctl, ref, cfg);
  std::printf("final e1: library %.17g, expression %.17g, fused %.17g, lean plant %.17g\n",
              a.final_e1, b.final_e1, c.final_e1, d.final_e1);
  std::printf("sum |e1|: library %.17g, expression %.17g, fused %.17g, lean plant %.17g\n",
              a.sum_abs_e1, b.sum_abs_e1, c.sum_abs_e1, d.sum_abs_e1);
  bool ok = true;
  auto check = [&ok](const char* what, const LoopResult& x, const LoopResult& y) {
    if (x.samples != adrcsm::bench::kSamples || y.samples != adrcsm::bench::kSamples) {
      std::fprintf(stderr, "loop_bench: %s: a run stopped early\n", what);
      ok = false;
    } else if (!(std::abs(x.final_e1 - y.final_e1) <= 1e-9)) {
      std::fprintf(stderr, "loop_bench: %s: final e1 differ by %.3g > 1e-9\n", what,
                   std::abs(x.final_e1 - y.final_e1));
      ok = false;
    }
  };
  check("library (a) vs fused (c)", a, c);
  check("expression (b) vs fused (c)", b, c);
  check("lean plant vs fused (c)", d, c);
  if (!ok) {
    std::fprintf(stderr, "loop_bench: the loops do not compute the same thing; aborting\n");
    std::abort();
  }
  std::printf("agreement: |a - c| = %.3g, |b - c| = %.3g, |lean - c| = %.3g (limit 1e-9)\n\n",
              std::abs(a.final_e1 - c.final_e1), std::abs(b.final_e1 - c.final_e1),
              std::abs(d.final_e1 - c.final_e1));
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  check_agreement();
  benchmark::RegisterBenchmark("loop/fused", BM_Fused)
      ->Unit(benchmark::kMicrosecond)
      ->ComputeStatistics("min", min_of);
  benchmark::RegisterBenchmark("loop/library", BM_Library, PlantKind::kPaper)
      ->Unit(benchmark::kMicrosecond)
      ->ComputeStatistics("min", min_of);
  benchmark::RegisterBenchmark("loop/expression", BM_Library, PlantKind::kExpression)
      ->Unit(benchmark::kMicrosecond)
      ->ComputeStatistics("min", min_of);
  benchmark::RegisterBenchmark("loop/diag-lean-plant", BM_Library, PlantKind::kLean)
      ->Unit(benchmark::kMicrosecond)
      ->ComputeStatistics("min", min_of);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
