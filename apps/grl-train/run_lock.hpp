#pragma once
// One writer per output directory: grl-train holds an exclusive flock on <out>/.grl-train.lock
// for the whole run (training, resume or --eval). A second grl-train on the same --out is
// refused with the holder's pid, whatever its flags (--force included). The lock dies with
// the process, so a killed run leaves no stale lock; the file itself stays (removing it would
// let a third process lock a new file while a second still holds the old one).

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace grl::train {

inline constexpr const char* run_lock_name = ".grl-train.lock";

/// The lock could not be taken: another process holds it (exit status 2).
class RunLocked : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RunLock {
 public:
  /// Creates `dir` if needed and locks it; throws RunLocked naming the holder's pid.
  explicit RunLock(const std::filesystem::path& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const auto path = dir / run_lock_name;
    // O_CLOEXEC: netconvert and sumo-gui must not inherit (and so keep) the lock.
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw std::runtime_error("cannot open the lock file '" + path.string() + "': " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      const std::string holder = read_holder();
      ::close(fd_);
      fd_ = -1;
      if (err != EWOULDBLOCK)
        throw std::runtime_error("cannot lock '" + path.string() + "': " + std::strerror(err));
      throw RunLocked("'" + dir.string() + "' is in use by another grl-train (" +
                      (holder.empty() ? std::string("pid not yet recorded") : "pid " + holder) + ", lock " +
                      path.string() + "); wait for it to end or choose another --out");
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size()))
      throw std::runtime_error("cannot write the lock file '" + path.string() + "': " + std::strerror(errno));
  }
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  ~RunLock() {
    if (fd_ >= 0) ::close(fd_);  // closing releases the flock
  }

 private:
  std::string read_holder() const {
    char buf[32] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    std::string s = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s;
  }

  int fd_ = -1;
};

}  // namespace grl::train
