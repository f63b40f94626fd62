// The adrcsm side of the peer comparison (bench/peers/run.sh): the closed loop of
// loop_bench (a), through adrcsm::sim::simulate with the built-in unmatched plant, as a
// user of the library would run it.
//
//   adrcsm_loop [--expression | --fused | --noisy] [MIN_SECONDS]
//
// --expression runs loop_bench's (b) instead (ExpressionPlant), --fused its hand-fused loop
// (c), --noisy (a) with the sensor layer on (an encoder and noise, bench::noisy_sensors()):
// all are there for profiling (docs/performance.md), the peers use the default.
//
// Runs the 10 s loop once (untimed: the result), then times runs until MIN_SECONDS
// (default 1) have passed, at least one, and prints, like every peer:
//   final_e1 = <e1 of the last sample, 17 significant digits>
//   seconds_per_sample = <fastest run / 10000>
//   runs = <timed runs>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "../loop_common.hpp"

int main(int argc, char** argv) {
  enum class Which { kLibrary, kExpression, kFused, kNoisy } which = Which::kLibrary;
  int arg = 1;
  if (arg < argc && std::strcmp(argv[arg], "--expression") == 0) {
    which = Which::kExpression;
    ++arg;
  } else if (arg < argc && std::strcmp(argv[arg], "--fused") == 0) {
    which = Which::kFused;
    ++arg;
  } else if (arg < argc && std::strcmp(argv[arg], "--noisy") == 0) {
    which = Which::kNoisy;
    ++arg;
  }
  const double min_seconds = arg < argc ? std::atof(argv[arg]) : 1.0;

  const auto plant = which == Which::kExpression ? adrcsm::bench::make_expression_plant()
                                                 : adrcsm::bench::make_paper_plant();
  const auto ctl = adrcsm::bench::make_brl_reso_controller();
  const adrcsm::sim::SineReference ref(1.0, 1.0, 0.0, 0.0);
  const adrcsm::sim::SimConfig cfg = adrcsm::bench::loop_config();
  adrcsm::sim::Instruments sensors(adrcsm::bench::noisy_sensors(), 1, cfg.sample_time, cfg.seed);
  adrcsm::sim::Instruments* io = which == Which::kNoisy ? &sensors : nullptr;
  auto run = [&] {
    return which == Which::kFused ? adrcsm::bench::run_fused()
                                  : adrcsm::bench::run_library(*plant, *ctl, ref, cfg, io);
  };

  const adrcsm::bench::LoopResult first = run();
  if (first.samples != adrcsm::bench::kSamples) {
    std::fprintf(stderr, "adrcsm_loop: the run stopped early\n");
    return 1;
  }

  using Clock = std::chrono::steady_clock;
  double best = 1e300, total = 0.0, sink = 0.0;
  int runs = 0;
  while (runs < 1 || total < min_seconds) {
    const auto t0 = Clock::now();
    const adrcsm::bench::LoopResult r = run();
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    sink += r.final_e1;
    best = dt < best ? dt : best;
    total += dt;
    ++runs;
  }
  if (sink != sink) return 1;  // keeps the runs observable
  std::printf("final_e1 = %.17g\n", first.final_e1);
  std::printf("seconds_per_sample = %.6g\n", best / static_cast<double>(first.samples));
  std::printf("runs = %d\n", runs);
  return 0;
}
