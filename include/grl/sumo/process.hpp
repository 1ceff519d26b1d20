#pragma once
// Runs an external program (netconvert) with its output in a log file; POSIX posix_spawnp,
// no shell, so paths need no quoting.

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace grl::sumo {

/// Starts `program args...` (PATH lookup) with stdout and stderr going to `log`; returns its
/// pid, or throws std::runtime_error naming the program (and `hint` when it is not found).
inline pid_t spawn_logged(const std::string& program, const std::vector<std::string>& args,
                          const std::filesystem::path& log, const std::string& hint = {}) {
  std::vector<char*> argv;
  std::vector<std::string> storage;
  storage.reserve(args.size() + 1);
  storage.push_back(program);
  storage.insert(storage.end(), args.begin(), args.end());
  for (auto& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    throw std::runtime_error("grl::sumo: cannot run '" + program + "': " + std::strerror(rc) +
                             (rc == ENOENT && !hint.empty() ? " (" + hint + ")" : std::string()));
  }
  return pid;
}

/// Runs `program args...` (PATH lookup), stdout and stderr to `log`. Throws std::runtime_error
/// when the program cannot be started or exits non-zero; the message quotes the log's end.
inline void run_program(const std::string& program, const std::vector<std::string>& args,
                        const std::filesystem::path& log) {
  const pid_t pid = spawn_logged(program, args, log,
                                 "not on PATH? install SUMO, e.g. apt-get install sumo, or set "
                                 "RampScenarioConfig::netconvert");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      throw std::runtime_error("grl::sumo: waiting for '" + program + "' failed: " + std::strerror(errno));
    }
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  std::string tail = text.str();
  if (tail.size() > 600) tail = "..." + tail.substr(tail.size() - 600);
  const std::string how = WIFEXITED(status) ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                            : "was killed by signal " + std::to_string(WTERMSIG(status));
  throw std::runtime_error("grl::sumo: '" + program + "' " + how + " (log " + log.string() + "):\n" + tail);
}

}  // namespace grl::sumo
