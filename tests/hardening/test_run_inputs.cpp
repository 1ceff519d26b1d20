// grl-train on inputs it used to take wrongly: an --eval without its run's configuration,
// SUMO options that clash with grl's own or stall SUMO, errors SUMO reports at load, paths
// with XML's special characters, scenario values outside what a road can carry, and the
// messages and hints of bad flags, and --help of the helper programs.

#include "run_program.hpp"

#include <doctest/doctest.h>

#include <string>
#include <vector>

using namespace grl_test;

namespace {

/// A small config without work_dir: the SUMO files go below --out.
std::string config_in_run_dir() {
  return R"({"random_steps": 50, "replay_capacity": 5000, "replay_start_size": 32, "batch_size": 8,
             "target_update_interval": 50, "episodes": 1, "test_episodes": 1,
             "scenario": {"horizon": 200, "warmup_steps": 20}})";
}

}  // namespace

TEST_CASE("--eval of a checkpoint without its run's config.json exits 2, with --config it evaluates") {
  const fs::path dir = fresh_dir("eval_no_config");
  write_text(dir / "config.json", config_in_run_dir());
  const Outcome trained = run_grl_train({"--config", (dir / "config.json").string(), "--out", (dir / "run").string(),
                                         "--algo", "dqn", "--quiet"});
  REQUIRE_MESSAGE(trained.status == 0, trained.output);
  fs::create_directories(dir / "bare");
  fs::copy_file(dir / "run" / "checkpoint.grl", dir / "bare" / "checkpoint.grl");
  const std::string ckpt = (dir / "bare" / "checkpoint.grl").string();
  const Outcome bare = run_grl_train({"--eval", ckpt, "--out", (dir / "e1").string(), "--quiet"});
  CAPTURE(bare.output);
  CHECK(bare.status == 2);
  CHECK(bare.output.find((dir / "bare" / "config.json").string() + " does not exist") != std::string::npos);
  CHECK(bare.output.find("--config FILE") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "e1"));
  const Outcome given = run_grl_train({"--eval", ckpt, "--config", (dir / "run" / "config.json").string(), "--out",
                                       (dir / "e2").string(), "--quiet"});
  CHECK_MESSAGE(given.status == 0, given.output);
  CHECK(rows_without_wall(dir / "e2" / "test.csv") == rows_without_wall(dir / "run" / "test.csv"));
}
