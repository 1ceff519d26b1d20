// grl-train on inputs that are easy to get wrong: an --eval without its run's configuration,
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

/// A greedy episode of the rule baseline into `out` with `extra` flags.
Outcome rule_eval(const fs::path& config, const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"--config", config.string(), "--algo", "rule", "--eval", "--episodes", "1",
                                "--out", out.string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_grl_train(args);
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

TEST_CASE("scenario.sumo_options that grl sets or that stall SUMO exit 2 naming the option and why") {
  const fs::path dir = fresh_dir("sumo_options_refused");
  write_text(dir / "config.json", config_in_run_dir());
  const std::vector<std::pair<std::string, std::string>> cases{
      {R"(["--step-length", "0.5"])", "scenario.step_length"},
      {R"(["--remote-port", "5"])", "wait for a TraCI client"},
      {R"(["--collision.action", "explode"])", "collision.action warn"},
      {R"(["--end=100"])", "scenario.horizon"},
      {R"(["-n", "other.net.xml"])", "generates the network"},
      {R"(["--fcd-output", "f.xml", "--save-configuration", "x.cfg"])", "exit instead of simulating"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& [options, why] = cases[i];
    CAPTURE(options);
    const fs::path out = dir / ("out" + std::to_string(i));
    const Outcome r = rule_eval(dir / "config.json", out, {"--set", "scenario.sumo_options=" + options});
    CAPTURE(r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find("key 'scenario.sumo_options[") != std::string::npos);
    CHECK(r.output.find(why) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("an error SUMO reports at load fails the run with exit 1, and the retry needs no --force") {
  const fs::path dir = fresh_dir("sumo_load_error");
  write_text(dir / "config.json", config_in_run_dir());
  const fs::path out = dir / "eval";
  // SUMO refuses the value (libsumo throws), or only prints "Error:" and goes on.
  for (const char* options : {R"(["--collision.stoptime", "abc"])",
                              R"(["--device.ssm.probability", "1", "--device.ssm.measures", "bogus"])"}) {
    CAPTURE(options);
    const Outcome r = rule_eval(dir / "config.json", out, {"--set", std::string("scenario.sumo_options=") + options});
    CAPTURE(r.output);
    CHECK(r.status == 1);
    CHECK(r.output.find("grl::sumo:") != std::string::npos);
    CHECK_FALSE(fs::exists(out / "done"));
  }
  CHECK(lines_of(slurp(out / "test.csv")).size() == 1);  // the failed attempt: a header only
  const Outcome retry = rule_eval(dir / "config.json", out);
  CHECK_MESSAGE(retry.status == 0, retry.output);
  CHECK(lines_of(slurp(out / "test.csv")).size() == 2);
}

TEST_CASE("an --out with & < \" and ' runs: grl escapes the paths it writes into SUMO's XML") {
  const fs::path dir = fresh_dir("xml_paths");
  write_text(dir / "config.json", config_in_run_dir());
  const fs::path out = dir / "a&b<c\"d'e";
  const Outcome r = rule_eval(dir / "config.json", out);
  CHECK_MESSAGE(r.status == 0, r.output);
  CHECK(lines_of(slurp(out / "test.csv")).size() == 2);
}

TEST_CASE("scenario values beyond what the road can carry exit 2 with the range, every preset's values pass") {
  const fs::path dir = fresh_dir("scenario_ranges");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"scenario.hv_inflow=5", "expected a number in [0.01, 1.5]"},
      {"scenario.hv_inflow=1e306", "expected a number in [0.01, 1.5]"},
      {"scenario.hv_inflow=1e-300", "expected a number in [0.01, 1.5]"},
      {"scenario.av_inflow=0.7", "hv_inflow + 2 av_inflow"},
      {"scenario.hv_max_speed=1000", "expected a number in [1, 70]"},
      {"scenario.ramp_length=1e9", "expected a number in [10, 10000]"},
      {"scenario.step_length=1e-9", "expected a number in [0.001, 10]"},
  };
  for (const auto& [set, says] : cases) {
    CAPTURE(set);
    const Outcome r = run_grl_train({"--set", set, "--out", (dir / "out").string(), "--print-config"});
    CAPTURE(r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find(says) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out"));
  }
  for (const char* preset : {"paper", "reference_code", "tuned"})
    for (const char* algo : {"dqn", "d3qn", "rule"}) {
      CAPTURE(preset);
      CAPTURE(algo);
      const Outcome r = run_grl_train({"--preset", preset, "--algo", algo, "--print-config"});
      CHECK_MESSAGE(r.status == 0, r.output);
    }
}

TEST_CASE("bad flags are reported as typed, hints name only files that exist, grl-probe has --help") {
  const fs::path dir = fresh_dir("flag_messages");
  const std::string out = (dir / "out").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--seed", "-1"}, "--seed -1: expected an integer >= 0"},
      {{"--stop-after", "0"}, "--stop-after 0: expected an integer >= 1"},
      {{"--checkpoint-every", "-1"}, "--checkpoint-every -1: expected an integer >= 0"},
  };
  for (const auto& [args, says] : cases) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--out", out});
    const Outcome r = run_grl_train(a);
    CAPTURE(r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find(says) != std::string::npos);
    CHECK(r.output.find("179769") == std::string::npos);  // no DBL_MAX
  }
  fs::create_directories(dir / "run" / "checkpoint.grl");
  write_text(dir / "run" / "config.json", "{}");
  const Outcome dir_resume = run_grl_train({"--resume", (dir / "run" / "checkpoint.grl").string()});
  CAPTURE(dir_resume.output);
  CHECK(dir_resume.status == 2);
  CHECK(dir_resume.output.find("a directory, not a checkpoint file") != std::string::npos);

  // A run killed before its first checkpoint: refused without --force, with no --resume hint.
  const fs::path killed = dir / "killed";
  write_text(dir / "config.json", config_in_run_dir());
  fs::create_directories(killed);
  write_text(killed / "train.csv", "episode,reward\n1,0.5\n");
  const Outcome again = run_grl_train({"--config", (dir / "config.json").string(), "--out", killed.string()});
  CAPTURE(again.output);
  CHECK(again.status == 2);
  CHECK(again.output.find("already holds a run (train.csv: 1 episodes)") != std::string::npos);
  CHECK(again.output.find("--resume") == std::string::npos);
  CHECK(again.output.find("--force") != std::string::npos);

  const Outcome help = run_program(GRL_PROBE_EXE, {"--help"});
  CHECK(help.status == 0);
  CHECK(help.output.find("RUN_DIR") != std::string::npos);
  CHECK(help.output.find("config.json") != std::string::npos);  // the positional's description
  CHECK(help.output.find("--help/config.json") == std::string::npos);
  const Outcome filter_help = run_program(GRL_FILTER_PROBE_EXE, {"--help"});
  CHECK(filter_help.status == 0);
  CHECK(filter_help.output.find("usage: grl-filter-probe") != std::string::npos);
}
