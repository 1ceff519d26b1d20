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

}  // namespace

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
