#pragma once
// Records the largest single heap allocation while armed, so a harness can assert that no
// input makes the loader allocate more than the input justifies (libFuzzer's
// -malloc_limit_mb catches only the absolute case). Uses the sanitizer allocator's hooks
// (the harnesses always run under ASan), which see malloc, new and new[] alike.

#include <sanitizer/allocator_interface.h>

#include <cstddef>

namespace grl_test {

namespace detail {
inline bool alloc_watch_armed = false;
inline std::size_t alloc_watch_largest = 0;
inline void alloc_watch_hook(const volatile void*, std::size_t n) {
  if (alloc_watch_armed && n > alloc_watch_largest) alloc_watch_largest = n;
}
inline void alloc_watch_free_hook(const volatile void*) {}
}  // namespace detail

/// Arms the watch for its lifetime; largest() is the biggest request seen meanwhile.
class AllocWatch {
 public:
  AllocWatch() {
    static const int installed =
        __sanitizer_install_malloc_and_free_hooks(detail::alloc_watch_hook, detail::alloc_watch_free_hook);
    (void)installed;
    detail::alloc_watch_largest = 0;
    detail::alloc_watch_armed = true;
  }
  ~AllocWatch() { detail::alloc_watch_armed = false; }
  AllocWatch(const AllocWatch&) = delete;
  AllocWatch& operator=(const AllocWatch&) = delete;
  std::size_t largest() const { return detail::alloc_watch_largest; }
};

}  // namespace grl_test
