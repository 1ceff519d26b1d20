#pragma once
// Helpers of the grl-train program tests: run it, read its files, fresh directories.

#include "scratch_dir.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#ifndef GRL_TRAIN_EXE
#error "GRL_TRAIN_EXE must name the grl-train executable"
#endif

namespace grl_test {

namespace fs = std::filesystem;

struct Outcome {
  int status = -1;     ///< exit status, or 128 + signal
  std::string output;  ///< stdout and stderr
};

inline std::string quote(const std::string& s) {
  std::string q(1, '\'');
  for (char c : s) {
    if (c == '\'') {
      q.append("'\\''");  // close, escaped quote, reopen
    } else {
      q.push_back(c);
    }
  }
  q.push_back('\'');
  return q;
}

/// Runs `exe` with `args`; stdin is closed so nothing can wait on it.
inline Outcome run_program(const std::string& exe, const std::vector<std::string>& args) {
  std::string cmd = quote(exe);
  for (const auto& a : args) {
    cmd.push_back(' ');
    cmd.append(quote(a));
  }
  cmd.append(" </dev/null 2>&1");
  Outcome out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.output.append(buf, n);
  const int raw = ::pclose(p);
  out.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  return out;
}

inline Outcome run_grl_train(const std::vector<std::string>& args) { return run_program(GRL_TRAIN_EXE, args); }

/// grl-train under /usr/bin/env: `env` holds env's own arguments ("-u", "DISPLAY", "PATH=...").
inline Outcome grl_train_with_env(const std::vector<std::string>& env, const std::vector<std::string>& args) {
  std::vector<std::string> all = env;
  all.push_back(GRL_TRAIN_EXE);
  all.insert(all.end(), args.begin(), args.end());
  return run_program("/usr/bin/env", all);
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

inline std::vector<std::string> split(const std::string& line, char sep = ',') {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) out.push_back(cell);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

/// An empty directory of this process's own (removed at exit; see scratch_dir.hpp).
inline fs::path fresh_dir(const std::string& name) { return fresh_scratch_dir(name); }

/// A CSV's lines without their last column, wall_seconds: the one column two runs of the
/// same configuration may differ in.
inline std::vector<std::string> rows_without_wall(const fs::path& csv) {
  std::vector<std::string> out;
  for (const auto& l : lines_of(slurp(csv))) out.push_back(l.substr(0, l.rfind(',')));
  return out;
}

/// A configuration small enough for a test: 300-step episodes (truncated), a tiny random
/// phase and replay, updates from the first episode on.
inline std::string small_config(const fs::path& work_dir) {
  return R"({"random_steps": 50, "replay_capacity": 5000, "replay_start_size": 32,
             "batch_size": 8, "target_update_interval": 50, "episodes": 2, "test_episodes": 1,
             "scenario": {"horizon": 300, "warmup_steps": 20, "work_dir": ")" +
         work_dir.string() + R"("}})";
}

}  // namespace grl_test
