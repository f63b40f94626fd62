#include "sweep/parallel.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <thread>

#ifdef ADRCSM_WITH_MPI
#include <mpi.h>
#endif

namespace adrcsm::sweep {
namespace {

// What went wrong in a run, as one line.
std::string failure_text(long index, const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return "run " + std::to_string(index) + " failed: " + x.what();
  } catch (...) {
    return "run " + std::to_string(index) + " failed: an exception of unknown type";
  }
}

// Calls fn(i) for the given indices on `jobs` threads; results by position. The first run
// that throws stops every thread from starting another, and its error is thrown as
// RunFailure once the running ones are done.
std::vector<RunResults> run_threads(const std::vector<long>& indices, int jobs,
                                    const std::function<RunResults(long)>& fn) {
  std::vector<RunResults> out(indices.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex first_mutex;
  std::string first;
  auto worker = [&] {
    for (std::size_t k; !failed && (k = next++) < indices.size();) {
      try {
        out[k] = fn(indices[k]);
      } catch (...) {
        const std::lock_guard lock(first_mutex);
        if (!failed.exchange(true)) first = failure_text(indices[k], std::current_exception());
      }
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(indices.size())));
  {
    std::vector<std::jthread> pool;
    for (int t = 1; t < n; ++t) pool.emplace_back(worker);
    worker();
  }
  if (failed) throw RunFailure(first);
  return out;
}

#ifdef ADRCSM_WITH_MPI
// A flat byte encoding of results, exact for doubles.
void put(std::string& b, const void* p, std::size_t n) { b.append(static_cast<const char*>(p), n); }
void put_string(std::string& b, const std::string& s) {
  const std::uint64_t n = s.size();
  put(b, &n, sizeof n);
  b += s;
}
template <class T>
T get(const char*& p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  p += sizeof v;
  return v;
}
std::string get_string(const char*& p) {
  const auto n = get<std::uint64_t>(p);
  std::string s(p, n);
  p += n;
  return s;
}

void encode(std::string& b, const RunResults& rs) {
  const std::uint64_t n = rs.size();
  put(b, &n, sizeof n);
  for (const auto& r : rs) {
    put_string(b, r.name);
    put_string(b, r.law);
    put_string(b, r.observer);
    put_string(b, r.status.message);
    const sim::SimStatus& st = r.status;
    put(b, &st.reason, sizeof st.reason);
    put(b, &st.samples, sizeof st.samples);
    put(b, &st.stop_time, sizeof st.stop_time);
    put(b, &st.fault_time, sizeof st.fault_time);
    put(b, &st.channel, sizeof st.channel);
    put(b, &st.faults, sizeof st.faults);
    const std::uint64_t nc = r.channels.size();
    put(b, &nc, sizeof nc);
    for (const auto& ch : r.channels) {
      put_string(b, ch.channel);
      put(b, &ch.metrics, sizeof ch.metrics);
    }
  }
}

RunResults decode(const char*& p) {
  RunResults rs(get<std::uint64_t>(p));
  for (auto& r : rs) {
    r.name = get_string(p);
    r.law = get_string(p);
    r.observer = get_string(p);
    sim::SimStatus& st = r.status;
    st.message = get_string(p);
    st.reason = get<sim::StopReason>(p);
    st.samples = get<long>(p);
    st.stop_time = get<double>(p);
    st.fault_time = get<double>(p);
    st.channel = get<int>(p);
    st.faults = get<unsigned>(p);
    r.channels.resize(get<std::uint64_t>(p));
    for (auto& ch : r.channels) {
      ch.channel = get_string(p);
      ch.metrics = get<sim::Metrics>(p);
    }
  }
  return rs;
}
#endif

}  // namespace

int mpi_rank() {
#ifdef ADRCSM_WITH_MPI
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) return 0;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
#else
  return 0;
#endif
}

int mpi_size() {
#ifdef ADRCSM_WITH_MPI
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) return 1;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
#else
  return 1;
#endif
}

// MPI starts only under a launcher (mpirun sets these), so a plain `adrcsm run` pays
// nothing for an MPI build.
MpiSession::MpiSession(int* argc, char*** argv) {
#ifdef ADRCSM_WITH_MPI
  if (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK"))
    MPI_Init(argc, argv);
#else
  (void)argc;
  (void)argv;
#endif
}

MpiSession::~MpiSession() {
#ifdef ADRCSM_WITH_MPI
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) MPI_Finalize();
#endif
}

namespace {

// Runs [start, end) (rank r takes the i with i % size == r) and returns the block's results
// in index order on rank 0, nothing on the other ranks.
std::vector<RunResults> run_block(long start, long end, int jobs,
                                  const std::function<RunResults(long)>& fn) {
  int rank = 0, size = 1;
#ifdef ADRCSM_WITH_MPI
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
#endif
  std::vector<long> mine;
  for (long i = start; i < end; ++i)
    if (i % size == rank) mine.push_back(i);
  if (size == 1) return run_threads(mine, jobs, fn);
  std::vector<RunResults> local;
  try {
    local = run_threads(mine, jobs, fn);
  } catch (const std::exception& e) {
    // The other ranks would wait in the gather for ever: end them all now. Nothing has
    // been published (rank 0 publishes after the last block).
    std::fprintf(stderr, "adrcsm sweep: rank %d: %s; stopping every rank\n", rank, e.what());
    std::fflush(stderr);
#ifdef ADRCSM_WITH_MPI
    MPI_Abort(MPI_COMM_WORLD, 1);
#endif
    throw;
  }
#ifdef ADRCSM_WITH_MPI
  std::string bytes;
  for (const auto& r : local) encode(bytes, r);
  int count = static_cast<int>(bytes.size());
  std::vector<int> counts(size), offsets(size);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string all;
  if (rank == 0) {
    int total_bytes = 0;
    for (int r = 0; r < size; ++r) offsets[r] = total_bytes, total_bytes += counts[r];
    all.resize(total_bytes);
  }
  MPI_Gatherv(bytes.data(), count, MPI_CHAR, all.data(), counts.data(), offsets.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  if (rank != 0) return {};
  std::vector<RunResults> out(end - start);
  for (int r = 0; r < size; ++r) {
    const char* p = all.data() + offsets[r];
    for (long i = start; i < end; ++i)
      if (i % size == r) out[i - start] = decode(p);
  }
  return out;
#else
  return local;
#endif
}

}  // namespace

bool run_each(long total, int jobs, const std::function<RunResults(long)>& fn,
              const std::function<void(long, RunResults&)>& emit, long block,
              const std::function<bool()>& stop) {
  bool emitter = false;
  for (long start = 0; start < total; start += block) {
    const long end = std::min(total, start + block);
    std::vector<RunResults> results = run_block(start, end, jobs, fn);
    if (!results.empty()) {  // rank 0
      emitter = true;
      for (long i = start; i < end; ++i) emit(i, results[i - start]);
    }
    if (!stop) continue;
    int halt = !results.empty() && stop() ? 1 : 0;
#ifdef ADRCSM_WITH_MPI
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (initialized && mpi_size() > 1) MPI_Bcast(&halt, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
    if (halt) break;
  }
  return emitter || (total == 0 && mpi_rank() == 0);
}

std::vector<RunResults> run_all(long total, int jobs, const std::function<RunResults(long)>& fn) {
  std::vector<RunResults> out;
  run_each(
      total, jobs, fn, [&](long, RunResults& r) { out.push_back(std::move(r)); }, total + 1);
  return out;
}

}  // namespace adrcsm::sweep
