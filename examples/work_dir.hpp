#pragma once
// Shared by examples 04, 05, 06 and 10: the folder an example writes its files to (SUMO scenario
// files, a checkpoint). It is GRL_EXAMPLE_WORK/<pid>, below the build tree, and is removed
// when the program ends: each run has its own, so the same example started twice at once
// (ctest -j with --repeat, or by hand while ctest runs) never shares a file. Keep one
// example::WorkDir alive for as long as its files are used (declare it before the
// environment, so the environment closes first).

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace example {

class WorkDir {
 public:
  WorkDir() : path_(std::filesystem::path(GRL_EXAMPLE_WORK) / std::to_string(::getpid())) {
    // A folder with this pid can only be a dead run's leftover: start empty.
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~WorkDir() {
    std::error_code ec;  // nothing to do about a failure at exit
    std::filesystem::remove_all(path_, ec);
  }
  WorkDir(const WorkDir&) = delete;
  WorkDir& operator=(const WorkDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string string() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace example
