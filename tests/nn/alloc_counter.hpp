#pragma once
// Counts global operator new calls while armed, for the no-allocation tests. Include in
// exactly one translation unit of a test binary (it replaces the global operators).

#include <Eigen/Core>

#include <cstddef>
#include <cstdlib>
#include <new>

namespace grl::test {
inline std::size_t allocation_count = 0;
inline bool counting_allocations = false;

/// Counts allocations for its lifetime; Eigen's own malloc guard is armed too when the
/// binary is built with EIGEN_RUNTIME_NO_MALLOC.
struct AllocationGuard {
  AllocationGuard() {
    allocation_count = 0;
    counting_allocations = true;
#ifdef EIGEN_RUNTIME_NO_MALLOC
    Eigen::internal::set_is_malloc_allowed(false);
#endif
  }
  ~AllocationGuard() { stop(); }
  std::size_t stop() {
    counting_allocations = false;
#ifdef EIGEN_RUNTIME_NO_MALLOC
    Eigen::internal::set_is_malloc_allowed(true);
#endif
    return allocation_count;
  }
};
}  // namespace grl::test

void* operator new(std::size_t n) {
  if (grl::test::counting_allocations) ++grl::test::allocation_count;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  if (grl::test::counting_allocations) ++grl::test::allocation_count;
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return ::operator new(n, a); }
// The operators above allocate with malloc, so free is the matching release; GCC cannot see
// that and warns.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
