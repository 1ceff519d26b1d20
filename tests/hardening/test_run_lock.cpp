// One writer per output directory: while a grl-train runs in --out D, a second one on D
// (a new run with --force, a --resume of its checkpoint, an --eval into D) exits 2 naming
// the first one's pid and changes nothing in D.

#include "run_program.hpp"
#include "spawn_grl_train.hpp"

#include <doctest/doctest.h>

#include <signal.h>
#include <sys/wait.h>

#include <string>
#include <vector>

using namespace grl_test;

TEST_CASE("a second grl-train on a running --out exits 2 naming the holder's pid, --force and --resume included") {
  const fs::path dir = fresh_dir("run_lock");
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const fs::path out = dir / "run";
  const pid_t holder = spawn_grl_train({GRL_TRAIN_EXE, "--config", (dir / "config.json").string(), "--out",
                                        out.string(), "--episodes", "200", "--checkpoint-every", "1", "--quiet"},
                                       dir / "holder.log");
  wait_for_rows(out / "train.csv", 2);  // episode 1's checkpoint is written before episode 2 runs
  REQUIRE(fs::exists(out / "checkpoint.grl"));
  const std::string train_before = slurp(out / "config.json") + slurp(out / "meta.json");
  const std::vector<std::vector<std::string>> intruders{
      {"--config", (dir / "config.json").string(), "--seed", "8", "--episodes", "2", "--out", out.string(), "--force",
       "--quiet"},
      {"--resume", (out / "checkpoint.grl").string(), "--quiet"},
      {"--algo", "rule", "--eval", "--episodes", "1", "--out", out.string(), "--quiet"},
  };
  for (const auto& args : intruders) {
    CAPTURE(args.front());
    const Outcome r = run_grl_train(args);
    CAPTURE(r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find("in use by another grl-train (pid " + std::to_string(holder) + ",") != std::string::npos);
  }
  CHECK(slurp(out / "config.json") + slurp(out / "meta.json") == train_before);
  REQUIRE(::kill(holder, SIGKILL) == 0);
  int raw = 0;
  REQUIRE(::waitpid(holder, &raw, 0) == holder);
  // The lock died with its holder: the run resumes.
  const Outcome resumed = run_grl_train({"--resume", (out / "checkpoint.grl").string(), "--stop-after", "1",
                                         "--quiet"});
  CHECK_MESSAGE(resumed.status == 0, resumed.output);
}
