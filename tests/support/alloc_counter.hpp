#pragma once
// Counts every global operator new of a test executable, for the tests that assert "no heap
// allocation": include in exactly ONE source of the binary (it replaces the global operators
// new and delete, plain, array, sized and aligned), then either
//
//   grl_test::AllocationGuard guard;        // count a scope
//   ... the code under test ...
//   CHECK(guard.stop() == 0);
//
// or read grl_test::allocations() before and after each phase. When the binary is built with
// EIGEN_RUNTIME_NO_MALLOC, a guard also arms Eigen's own malloc check for its lifetime.

#include <Eigen/Core>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace grl_test {

namespace detail {
inline std::atomic<long> allocation_counter{0};
}  // namespace detail

/// operator new calls of this process so far, all threads.
inline long allocations() { return detail::allocation_counter.load(std::memory_order_relaxed); }

/// Counts the allocations from its construction until stop() (or its destruction).
class AllocationGuard {
 public:
  AllocationGuard() : start_(allocations()) {
#ifdef EIGEN_RUNTIME_NO_MALLOC
    Eigen::internal::set_is_malloc_allowed(false);
#endif
  }
  ~AllocationGuard() { stop(); }
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;

  /// Ends the count (once; later calls return the same number) and returns it.
  long stop() {
    if (counting_) {
      counted_ = allocations() - start_;
      counting_ = false;
#ifdef EIGEN_RUNTIME_NO_MALLOC
      Eigen::internal::set_is_malloc_allowed(true);
#endif
    }
    return counted_;
  }

 private:
  long start_;
  long counted_ = 0;
  bool counting_ = true;
};

}  // namespace grl_test

// noinline: keeps g++ from pairing an inlined malloc with a delete, or new with a free
// (-Wmismatched-new-delete); the pairs below match by construction.
__attribute__((noinline)) void* operator new(std::size_t n) {
  grl_test::detail::allocation_counter.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
__attribute__((noinline)) void* operator new[](std::size_t n) { return operator new(n); }
__attribute__((noinline)) void* operator new(std::size_t n, std::align_val_t a) {
  grl_test::detail::allocation_counter.fetch_add(1, std::memory_order_relaxed);
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;  // size: a multiple of al
  throw std::bad_alloc();
}
__attribute__((noinline)) void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete[](void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
