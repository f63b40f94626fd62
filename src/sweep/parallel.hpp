// Runs indexed jobs on threads, and across MPI ranks when built with ADRCSM_WITH_MPI.
#pragma once

#include <functional>
#include <stdexcept>
#include <vector>

#include "report/writers.hpp"

namespace adrcsm::sweep {

/// The most threads sweep and tune take (--jobs, and Python's jobs=).
inline constexpr int kMaxJobs = 1024;

using RunResults = std::vector<report::ControllerResult>;

/// A run of run_all() threw: "run I failed: WHAT".
struct RunFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Calls fn(i) for i in [0, total) on `jobs` threads (per MPI rank; rank r takes the runs
/// with i % size == r) and returns every result in index order on rank 0. Other ranks
/// return an empty vector. Results do not depend on jobs or on the number of ranks.
/// When fn throws, no thread starts another run and RunFailure is thrown when the running
/// ones end; across MPI ranks the failing rank prints the error and ends every rank with
/// MPI_Abort (exit status 1), so no rank waits for a result that never comes.
std::vector<RunResults> run_all(long total, int jobs, const std::function<RunResults(long)>& fn);

/// run_all() in blocks of `block` runs: after each block, rank 0 calls emit(i, results of
/// run i) for the block's runs in index order, so that memory holds one block, not every
/// run. Returns whether this process emitted (rank 0), false on the other ranks. When
/// `stop` is given, rank 0 asks it after each block and every rank ends there if it says
/// true (a write that failed: no point in running on); `stop` is then not asked again.
bool run_each(long total, int jobs, const std::function<RunResults(long)>& fn,
              const std::function<void(long, RunResults&)>& emit, long block = 4096,
              const std::function<bool()>& stop = {});

/// This process's MPI rank (0 without MPI) and whether it should print.
int mpi_rank();
/// The number of MPI ranks (1 without MPI).
int mpi_size();

/// Starts and stops MPI around main() when built with it; does nothing otherwise.
struct MpiSession {
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
};

}  // namespace adrcsm::sweep
