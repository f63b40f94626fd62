// Counts every heap allocation of the test binary that includes this header (include it in
// exactly one translation unit: it replaces the global operator new and delete).
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

// GCC cannot see that this operator new and operator delete are a malloc/free pair.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace adrcsm_test {
inline std::atomic<long> g_allocations{0};
}  // namespace adrcsm_test

void* operator new(std::size_t n) {
  ++adrcsm_test::g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
