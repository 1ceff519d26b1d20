// What grl-train leaves in its --out: actions.csv holds exactly the requests test.csv counts,
// --force leaves nothing of the run it replaces, the SUMO files of a moved run stay inside
// it, and an interrupted evaluation's hint names no checkpoint.

#include "run_program.hpp"
#include "spawn_grl_train.hpp"

#include <doctest/doctest.h>

#include <signal.h>
#include <sys/wait.h>

#include <array>
#include <string>
#include <vector>

using namespace grl_test;

namespace {

std::string small_eval_config(const fs::path& work_dir) {
  return R"({"test_episodes": 1, "scenario": {"horizon": 300, "warmup_steps": 20, "work_dir": ")" +
         work_dir.string() + R"("}})";
}

/// grl-train run in `cwd` (relative paths in `args` are relative to it).
Outcome run_in(const fs::path& cwd, const std::vector<std::string>& args) {
  std::string script = "cd ";
  script += quote(cwd.string());
  script += " && exec ";
  script += quote(GRL_TRAIN_EXE);
  for (const auto& a : args) {
    script += ' ';
    script += quote(a);
  }
  return run_program("/bin/sh", {"-c", script});
}

}  // namespace

TEST_CASE("actions.csv holds the requests test.csv counts, with their outcome, a baseline SUMO steers has none") {
  const fs::path dir = fresh_dir("actions_counts");
  write_text(dir / "config.json", small_eval_config(dir / "sumo"));
  for (const char* algo : {"random", "always_right"}) {
    CAPTURE(algo);
    const fs::path out = dir / algo;
    const Outcome r = run_grl_train({"--config", (dir / "config.json").string(), "--algo", algo, "--eval", "--out",
                                     out.string(), "--mode", "rl_safe", "--trajectories", "--quiet"});
    REQUIRE_MESSAGE(r.status == 0, r.output);
    const auto test = split(lines_of(slurp(out / "test.csv")).at(1));
    const auto lines = lines_of(slurp(out / "episode-1" / "actions.csv"));
    REQUIRE(lines.size() > 1);
    CHECK(lines[0] == "step,time,slot,vehicle,requested,applied,lane_before,lane_after,outcome");
    std::array<long, 3> requested{};
    long blocked = 0;
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const auto cells = split(lines[i]);
      REQUIRE(cells.size() == 9);
      ++requested.at(std::stoul(cells[4]));
      CHECK((cells[8] == "sent" || cells[8] == "kept" || cells[8] == "blocked"));
      CHECK((cells[5] == "0") == (cells[8] == "blocked"));
      blocked += cells[8] == "blocked";
    }
    const double total = static_cast<double>(requested[0] + requested[1] + requested[2]);
    for (int a = 0; a < 3; ++a) {
      CAPTURE(a);
      CHECK(static_cast<double>(requested.at(static_cast<std::size_t>(a))) / total ==
            doctest::Approx(std::stod(test.at(12 + static_cast<std::size_t>(a)))).epsilon(1e-12));
    }
    CHECK(blocked == std::stol(test.at(15)));
  }
  const Outcome rule = run_grl_train({"--config", (dir / "config.json").string(), "--algo", "rule", "--eval",
                                      "--out", (dir / "rule").string(), "--trajectories", "--quiet"});
  REQUIRE_MESSAGE(rule.status == 0, rule.output);
  CHECK(lines_of(slurp(dir / "rule" / "episode-1" / "actions.csv")).size() == 1);  // the header only
}

TEST_CASE("--force clears the outputs of the run it replaces and nothing else") {
  const fs::path dir = fresh_dir("force_clears");
  write_text(dir / "config.json", small_eval_config(dir / "sumo"));
  const fs::path out = dir / "eval";
  const std::vector<std::string> args{"--config", (dir / "config.json").string(), "--algo", "always_right",
                                      "--eval", "--out", out.string(), "--trajectories", "--quiet"};
  std::vector<std::string> two = args;
  two.insert(two.end(), {"--episodes", "2"});
  const Outcome first = run_grl_train(two);
  REQUIRE_MESSAGE(first.status == 0, first.output);
  REQUIRE(fs::exists(out / "episode-2" / "actions.csv"));
  write_text(out / "checkpoint.grl.tmp4242-0", "half a checkpoint");
  write_text(out / "notes.txt", "mine");
  std::vector<std::string> one = args;
  one.insert(one.end(), {"--episodes", "1", "--force"});
  const Outcome second = run_grl_train(one);
  REQUIRE_MESSAGE(second.status == 0, second.output);
  CHECK(fs::exists(out / "episode-1" / "actions.csv"));
  CHECK_FALSE(fs::exists(out / "episode-2"));
  CHECK_FALSE(fs::exists(out / "checkpoint.grl.tmp4242-0"));
  CHECK(slurp(out / "notes.txt") == "mine");
}

TEST_CASE("the SUMO files of a run moved and resumed from elsewhere stay inside it") {
  const fs::path dir = fresh_dir("moved_run");
  write_text(dir / "config.json",
             R"({"random_steps": 50, "replay_capacity": 5000, "replay_start_size": 32, "batch_size": 8,
                 "target_update_interval": 50, "episodes": 2, "test_episodes": 1,
                 "scenario": {"horizon": 200, "warmup_steps": 20}})");
  const Outcome part = run_in(dir, {"--config", "config.json", "--out", "run", "--stop-after", "1", "--quiet"});
  REQUIRE_MESSAGE(part.status == 0, part.output);
  CHECK(slurp(dir / "run" / "config.json").find("\"work_dir\": \"sumo\"") != std::string::npos);
  CHECK(fs::exists(dir / "run" / "sumo"));
  fs::rename(dir / "run", dir / "moved");
  fs::create_directories(dir / "elsewhere");
  const Outcome resumed = run_in(dir / "elsewhere", {"--resume", "../moved/checkpoint.grl", "--quiet"});
  REQUIRE_MESSAGE(resumed.status == 0, resumed.output);
  CHECK(fs::exists(dir / "moved" / "done"));
  CHECK_FALSE(fs::exists(dir / "run"));
  CHECK(fs::is_empty(dir / "elsewhere"));
}

TEST_CASE("an evaluation stopped by SIGINT says to run it again, naming no checkpoint") {
  const fs::path dir = fresh_dir("eval_sigint");
  write_text(dir / "config.json", small_eval_config(dir / "sumo"));
  const fs::path out = dir / "eval";
  const pid_t pid = spawn_grl_train({GRL_TRAIN_EXE, "--config", (dir / "config.json").string(), "--algo", "random",
                                     "--eval", "--episodes", "200", "--out", out.string()},
                                    dir / "eval.log");
  wait_for_rows(out / "test.csv", 1);
  REQUIRE(::kill(pid, SIGINT) == 0);
  int raw = 0;
  REQUIRE(::waitpid(pid, &raw, 0) == pid);
  const std::string log = slurp(dir / "eval.log");
  CAPTURE(log);
  REQUIRE(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 128 + SIGINT);
  CHECK(log.find("run it again with --force") != std::string::npos);
  CHECK(log.find("--resume") == std::string::npos);
  CHECK_FALSE(fs::exists(out / "checkpoint.grl"));
}
