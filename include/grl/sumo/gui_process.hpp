#pragma once
// sumo-gui as a child process that grl starts and watches itself, so a sumo-gui that cannot
// open its display, dies or never answers fails the run within seconds with a message of
// grl's own, instead of libtraci's minute of connection retries, and leaves no child behind.

#include <grl/sumo/process.hpp>

#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace grl::sumo {

namespace detail {

/// A TCP port on localhost that is free now (the kernel's pick).
inline int free_local_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error(std::string("grl::sumo: no socket for sumo-gui's TraCI port: ") + std::strerror(errno));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0;
  ::close(fd);
  if (!ok) throw std::runtime_error(std::string("grl::sumo: no free port for sumo-gui's TraCI server: ") + std::strerror(errno));
  return ntohs(addr.sin_port);
}

inline std::string file_tail(const std::filesystem::path& path, std::size_t max = 400) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s.size() > max ? "..." + s.substr(s.size() - max) : s;
}

}  // namespace detail

/// A sumo-gui child with a TraCI server on a port of its own; killed and reaped on destruction
/// unless it ended by itself.
class GuiProcess {
 public:
  /// Starts `binary args... --remote-port P` (PATH lookup) with its output in `log`, then
  /// calls `connect(P)` until it succeeds (it throws while sumo-gui is not listening yet).
  /// Throws std::runtime_error, naming the display and the binary, when sumo-gui exits first
  /// or does not answer within `timeout`.
  template <class Connect>
  GuiProcess(const std::string& binary, std::vector<std::string> args, const std::filesystem::path& log,
             Connect&& connect, std::chrono::milliseconds timeout = std::chrono::seconds(20))
      : binary_(binary) {
    const int port = detail::free_local_port();
    args.insert(args.end(), {"--remote-port", std::to_string(port)});
    try {
      pid_ = spawn_logged(binary_, args, log);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(e.what() + std::string(" (") + where() + ")");
    }
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        const std::string how = WIFEXITED(status) ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                                  : "was killed by signal " + std::to_string(WTERMSIG(status));
        throw std::runtime_error("grl::sumo: " + binary_ + " " + how + " before accepting a TraCI connection (" +
                                 where() + ", log " + log.string() + "): " + detail::file_tail(log));
      }
      try {
        connect(port);
        return;
      } catch (...) {  // not listening yet
      }
      if (std::chrono::steady_clock::now() >= deadline) {
        stop();
        throw std::runtime_error("grl::sumo: " + binary_ + " did not accept a TraCI connection on port " +
                                 std::to_string(port) + " within " + std::to_string(timeout.count() / 1000) + " s (" +
                                 where() + ", log " + log.string() + "); it was stopped");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  GuiProcess(const GuiProcess&) = delete;
  GuiProcess& operator=(const GuiProcess&) = delete;
  ~GuiProcess() { finish(std::chrono::seconds(5)); }

  /// Waits up to `grace` for sumo-gui to end by itself (it quits on close with --quit-on-end),
  /// then kills it.
  void finish(std::chrono::milliseconds grace) {
    const auto deadline = std::chrono::steady_clock::now() + grace;
    while (pid_ > 0 && std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) pid_ = -1;
      else std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    stop();
  }

 private:
  std::string where() const {
    const char* display = std::getenv("DISPLAY");
    return "DISPLAY '" + std::string(display ? display : "") + "', binary '" + binary_ + "'";
  }

  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    while (::waitpid(pid_, nullptr, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
  }

  std::string binary_;
  pid_t pid_ = -1;
};

}  // namespace grl::sumo
