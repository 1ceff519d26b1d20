#pragma once
// Unique scratch directories for tests that touch the file system.
//
// ctest runs every test case as its own process, several at once (-j), and two build trees
// of one checkout may run their suites at the same time: a fixed file name in the build tree
// or in /tmp is shared by all of them. A ScratchDir is a new directory under
// std::filesystem::temp_directory_path() (so TMPDIR is honoured), named
// grl-test-<name>-<pid>-<counter>, created with a plain mkdir that fails when the name
// exists (a stale directory of a dead process with the same pid is never reused), and
// removed with its contents on destruction.

#include <errno.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

namespace grl_test {

class ScratchDir {
 public:
  /// `name` says what the directory is for; one path component, no '/'.
  explicit ScratchDir(std::string_view name) : owner_(::getpid()) {
    namespace fs = std::filesystem;
    if (name.empty() || name.find('/') != std::string_view::npos)
      throw std::invalid_argument("grl_test::ScratchDir: name '" + std::string(name) +
                                  "' must be one non-empty path component");
    const fs::path root = fs::temp_directory_path();
    const std::string stem = "grl-test-" + std::string(name) + "-" + std::to_string(owner_) + "-";
    for (int attempt = 0; attempt < 1000; ++attempt) {
      fs::path candidate = root / (stem + std::to_string(next_number()));
      std::error_code ec;
      if (fs::create_directory(candidate, ec)) {
        path_ = std::move(candidate);
        return;
      }
      if (ec) {
        throw std::runtime_error("grl_test::ScratchDir: cannot create '" + candidate.string() +
                                 "': " + ec.message());
      }
      // It existed already: left behind by a dead process with the same pid. Try the next.
    }
    throw std::runtime_error("grl_test::ScratchDir: no free name '" + (root / stem).string() +
                             "<n>' after 1000 attempts");
  }

  /// Removes the directory and everything in it, but only in the process that made it: a
  /// child that exits through the static destructors must not delete its parent's files.
  ~ScratchDir() {
    if (path_.empty() || ::getpid() != owner_) return;
    std::error_code ec;  // nothing useful to do with a failure while tearing down
    std::filesystem::remove_all(path_, ec);
  }

  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const noexcept { return path_; }
  std::filesystem::path operator/(const std::filesystem::path& p) const { return path_ / p; }
  std::string string() const { return path_.string(); }

 private:
  static unsigned long next_number() {
    static std::atomic<unsigned long> counter{0};
    return counter.fetch_add(1);
  }

  std::filesystem::path path_;
  ::pid_t owner_;
};

/// This process's scratch directory, removed at exit: for helpers that hand out plain paths
/// (so their call sites keep `const fs::path dir = helper(...)`). Paths below it are unique to
/// the process, and a test case run by ctest is a process of its own. Named after the
/// program, so a directory left by a crash says which test binary left it.
inline const ScratchDir& process_scratch() {
#ifdef __GLIBC__
  static const ScratchDir dir(program_invocation_short_name);  // <errno.h>, GNU
#else
  static const ScratchDir dir("process");
#endif
  return dir;
}

/// `<process scratch>/<name>`, the same path for the same name within one process (for
/// files a test case reopens by name, such as a cached SUMO network). Not created.
inline std::filesystem::path scratch_path(const std::string& name) {
  return process_scratch() / name;
}

/// `<process scratch>/<name>` as a new empty directory (emptied if this process used it).
inline std::filesystem::path fresh_scratch_dir(const std::string& name) {
  const std::filesystem::path d = scratch_path(name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace grl_test
