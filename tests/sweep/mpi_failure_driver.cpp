// Run under mpirun by the test run_all_mpi_rank_failure: the run with index 1 (on rank 1 of
// 2) throws; every rank must end promptly with exit status 1 and rank 1's error on stderr,
// where a rank waiting in the gather used to hang.
#include <chrono>
#include <cstdio>
#include <new>
#include <thread>

#include "sweep/parallel.hpp"

int main(int argc, char** argv) {
  adrcsm::sweep::MpiSession mpi(&argc, &argv);
  try {
    const auto out = adrcsm::sweep::run_all(4, 1, [](long i) -> adrcsm::sweep::RunResults {
      if (i == 1) throw std::bad_alloc();
      if (i == 0) std::this_thread::sleep_for(std::chrono::milliseconds(200));
      return {};
    });
    std::printf("completed %zu runs\n", out.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "driver: %s\n", e.what());
    return 1;
  }
}
