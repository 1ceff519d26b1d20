#pragma once
// Counts every global operator new of this test executable (include in ONE source only):
// the allocation-free tests read the counter around the code under test.

#include <atomic>
#include <cstdlib>
#include <new>

namespace grl_test {
inline std::atomic<long> allocations{0};
}  // namespace grl_test

// noinline: keeps g++ from pairing an inlined malloc with a free (-Wmismatched-new-delete).
__attribute__((noinline)) void* operator new(std::size_t n) {
  grl_test::allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
__attribute__((noinline)) void* operator new[](std::size_t n) { return operator new(n); }
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete[](void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
