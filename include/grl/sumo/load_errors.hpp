#pragma once
// SUMO reports some faults of a scenario (an option value it does not know, a device it
// cannot build) only as "Error: ..." on stderr and goes on. While libsumo loads a scenario
// and runs its warm-up, grl sends this process's stderr to a file (SUMO writes it
// unbuffered, unlike its --error-log), passes it on afterwards, and fails the load on an
// "Error:" line in it.

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace grl::sumo {

class StderrCapture {
 public:
  /// From now on, fd 2 writes into `path` (truncated); a failure to redirect captures nothing.
  explicit StderrCapture(const std::filesystem::path& path) : path_(path) {
    std::cerr.flush();
    std::fflush(stderr);
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return;
    saved_ = ::dup(2);
    if (saved_ < 0 || ::dup2(fd, 2) < 0) {
      if (saved_ >= 0) ::close(saved_);
      saved_ = -1;
    }
    ::close(fd);
  }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;
  ~StderrCapture() { finish(); }

  /// Restores stderr, writes what was captured to it and returns the captured "Error:" lines
  /// ("" when none).
  std::string finish() {
    if (saved_ < 0) return {};
    std::cerr.flush();
    std::fflush(stderr);
    ::dup2(saved_, 2);
    ::close(saved_);
    saved_ = -1;
    std::ifstream in(path_, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    const std::string all = text.str();
    std::cerr << all;
    std::string errors;
    std::istringstream lines(all);
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("Error:", 0) == 0) errors += (errors.empty() ? "" : "; ") + line;
    return errors;
  }

 private:
  std::filesystem::path path_;
  int saved_ = -1;
};

}  // namespace grl::sumo
