// run_all: results in index order whatever the threads; a run that throws ends the sweep with
// its error instead of terminating the process.
#include <gtest/gtest.h>

#include <atomic>
#include <new>
#include <stdexcept>
#include <string>

#include "sweep/parallel.hpp"

namespace adrcsm::sweep {
namespace {

RunResults named(long i) {
  report::ControllerResult r;
  r.name = "run" + std::to_string(i);
  return {r};
}

TEST(RunAll, ResultsAreInIndexOrderForAnyNumberOfThreads) {
  for (const int jobs : {1, 2, 7}) {
    const auto out = run_all(23, jobs, named);
    ASSERT_EQ(out.size(), 23u);
    for (long i = 0; i < 23; ++i) EXPECT_EQ(out[i].at(0).name, "run" + std::to_string(i));
  }
}

TEST(RunAll, AThrowingRunEndsTheSweepWithItsErrorOnAnyNumberOfThreads) {
  for (const int jobs : {1, 2}) {
    std::atomic<long> started{0};
    try {
      run_all(1000, jobs, [&](long i) -> RunResults {
        ++started;
        if (i == 5) throw std::bad_alloc();
        return named(i);
      });
      FAIL() << "no error with jobs = " << jobs;
    } catch (const RunFailure& e) {
      EXPECT_EQ(std::string(e.what()), "run 5 failed: std::bad_alloc") << "jobs = " << jobs;
    }
    // No thread starts a run after the failure (each may finish the one it holds).
    EXPECT_LE(started.load(), 5 + 1 + jobs) << "jobs = " << jobs;
  }
}

TEST(RunAll, AnExceptionOfUnknownTypeIsReportedToo) {
  try {
    run_all(3, 2, [](long i) -> RunResults {
      if (i == 2) throw 42;
      return named(i);
    });
    FAIL() << "no error";
  } catch (const RunFailure& e) {
    EXPECT_EQ(std::string(e.what()), "run 2 failed: an exception of unknown type");
  }
}

}  // namespace
}  // namespace adrcsm::sweep
