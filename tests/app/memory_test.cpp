// Peak memory of the command does not grow with the work: a run's with its duration (traces
// streamed, --decimate; metrics in O(1); figures drawn from the traces column by column), a
// sweep's with its number of grid points (rows streamed block by block, statistics written as
// each point ends). A Monte Carlo point keeps its draws' values for their percentiles: 8
// bytes per draw, controller and metric shown (docs/sweeps.md), and nothing else per run.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/scenarios.hpp"
#include "support/temp_dir.hpp"

namespace {

using adrcsm_test::TempDir;

// Runs `adrcsm ARGS` in `dir` and returns its peak resident memory [KiB] (wait4's
// ru_maxrss of that child alone), or -1 if it did not exit with 0.
long peak_kib(const TempDir& dir, const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dir.path().c_str()) != 0) ::_exit(127);
    std::vector<char*> argv{const_cast<char*>(ADRCSM_CLI)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(ADRCSM_CLI, argv.data());
    ::_exit(127);
  }
  int status = 0;
  rusage usage{};
  if (::wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return -1;
  return usage.ru_maxrss;
}

// One controller on the nominal plant, 0.01 s per sweep run (10 samples).
const std::string& kTiny = adrcsm_test::kNominalBrl;

// Under AddressSanitizer (scripts/sanitize.sh) the allocator's quarantine keeps freed memory
// on purpose, and the peak says nothing about the program.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

using Args = std::vector<std::string>;

// The peak memory [KiB] of `adrcsm args(small)` and of `adrcsm args(large)`, run in a fresh
// folder holding kTiny as m.toml; each writes to its own folder out-N (N the size given).
class Memory : public ::testing::Test {
 protected:
  void SetUp() override {
    if (kSanitized) GTEST_SKIP() << "peak memory under AddressSanitizer measures its quarantine";
    dir_.write("m.toml", kTiny);
  }
  struct Peaks {
    long small, large;
  };
  Peaks peaks(const std::function<Args(const std::string&)>& args, const std::string& small,
              const std::string& large) {
    auto peak = [&](const std::string& n) {
      Args a = args(n);
      a.insert(a.end(), {"-o", "out-" + n});
      const long kib = peak_kib(dir_, a);
      EXPECT_GT(kib, 0) << "adrcsm did not exit with 0 for " << n;
      return kib;
    };
    return {peak(small), peak(large)};
  }
  TempDir dir_;
};

// A sweep of kTiny's 0.01 s runs with `args` and plant.b drawn in [0.9, 1.1], no figures.
Args tiny_sweep(Args args) {
  args.insert(args.begin(), {"-q", "sweep", "m.toml"});
  args.insert(args.end(), {"--vary", "plant.b=uniform(0.9,1.1)", "--set",
                           "simulation.duration=0.01", "--no-figures"});
  return args;
}

TEST_F(Memory, ASweepsPeakDoesNotGrowWithItsRuns) {
  const auto [small, large] = peaks(
      [](const std::string& runs) {
        return tiny_sweep({"--samples", runs});
      },
      "4000", "40000");
  // Holding every run's scenario (about 1.4 KiB each) or result (0.35 KiB) would add 12 to
  // 50 MiB for the 36000 more runs; the values of the 3 default metrics add 0.8 MiB.
  EXPECT_LT(large - small, 4096) << small << " KiB for 4000 runs, " << large << " KiB for 40000";
}

TEST_F(Memory, AMonteCarloPointHoldsEightBytesPerDrawAndMetric) {
  const auto [small, large] = peaks(
      [](const std::string& runs) {
        return tiny_sweep({"--samples", runs, "--metric", "all"});
      },
      "4000", "40000");
  // 36000 more draws of 12 metrics: 3375 KiB of values, reserved once; 1 MiB for the rest.
  const long values_kib = 36000L * 12 * 8 / 1024;
  EXPECT_LT(large - small, values_kib + 1024)
      << small << " KiB for 4000 draws, " << large << " KiB for 40000";
}

TEST_F(Memory, ASweepsPeakDoesNotGrowWithItsGridPoints) {
  // 2000 against 20000 grid points of 2 draws each; the statistics of every point are
  // written as it ends (stats.json, stats-BRL.csv) and summary.md keeps 20.
  const auto [small, large] = peaks(
      [](const std::string& points) {
        return tiny_sweep(
            {"--grid", "controller.BRL.c1=1:10:" + points, "--samples", "2", "--metric", "all"});
      },
      "2000", "20000");
  // Keeping each point's statistics (12 metrics of 9 numbers: 0.9 KiB) would add 16 MiB.
  EXPECT_LT(large - small, 2048) << small << " KiB for 2000 points, " << large << " KiB for 20000";
}

TEST_F(Memory, ARunsPeakDoesNotGrowWithItsDuration) {
  const auto [small, large] = peaks(
      [](const std::string& duration) {
        return Args{"-q",         "run",  "m.toml", "--no-figures",
                    "--decimate", "1000", "--set",  "simulation.duration=" + duration};
      },
      "10", "200");
  EXPECT_LT(large - small, 2048) << small << " KiB for 1e4 samples, " << large
                                 << " KiB for 2e5 samples";
}

TEST_F(Memory, ARunsFiguresDoNotHoldItsTraces) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "gnuplot is not on PATH; figures cannot be drawn";
  // Every row written (no --decimate): 1e4 against 2e5 rows, 1.9 MB against 38 MB of trace
  // that the six figures read. Holding the rows (80 bytes each) would add 15 MiB.
  const auto [small, large] = peaks(
      [](const std::string& duration) {
        return Args{"-q", "run", "m.toml", "--set", "simulation.duration=" + duration};
      },
      "10", "200");
  EXPECT_LT(large - small, 4096) << small << " KiB for 1e4 samples, " << large
                                 << " KiB for 2e5 samples";
}

}  // namespace
