// grl-train refuses bad input: every invalid configuration exits with status 2, names the
// key in its message and writes nothing; unusable checkpoints exit with status 3 and leave
// the run as it was.

#include "run_program.hpp"

#include <doctest/doctest.h>

#include <string>
#include <utility>
#include <vector>

using namespace grl_test;

namespace {

/// Runs with `config_text` as --config; expects exit 2, `key` quoted in the message and no
/// output directory.
void check_config_rejected(const std::string& name, const std::string& config_text,
                           const std::string& key, const std::vector<std::string>& extra = {}) {
  CAPTURE(name);
  CAPTURE(config_text);
  const fs::path dir = fresh_dir("cli_" + name);
  write_text(dir / "config.json", config_text);
  std::vector<std::string> args{"--config", (dir / "config.json").string(), "--out", (dir / "out").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const Outcome r = run_grl_train(args);
  CAPTURE(r.output);
  CHECK(r.status == 2);
  CHECK(r.output.find("'" + key + "'") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out"));
}

}  // namespace

TEST_CASE("unknown keys and wrong types exit 2, name the key and write nothing") {
  check_config_rejected("unknown", R"({"learning_rat": 0.001})", "learning_rat");
  check_config_rejected("unknown_nested", R"({"scenario": {"ramps": [1, 2]}})", "scenario.ramps");
  check_config_rejected("type", R"({"batch_size": "32"})", "batch_size");
  check_config_rejected("type_nested", R"({"scenario": {"hv_hv_edges": "yes"}})", "scenario.hv_hv_edges");
}

TEST_CASE("out-of-range hyper-parameters exit 2 with the key, the value and the range") {
  check_config_rejected("lr_zero", R"({"learning_rate": 0})", "learning_rate");
  check_config_rejected("lr_negative", R"({"learning_rate": -0.5})", "learning_rate");
  check_config_rejected("batch_zero", R"({"batch_size": 0})", "batch_size");
  check_config_rejected("epsilon", R"({"epsilon": 1.5})", "epsilon");
  check_config_rejected("gamma", R"({"gamma": 2})", "gamma");
  check_config_rejected("replay_memory", R"({"replay_capacity": 1e15})", "replay_capacity");
}

TEST_CASE("--set goes through the same validation: exit 2 naming the key, nothing written") {
  const fs::path dir = fresh_dir("cli_set");
  for (const auto& [set, key] : std::vector<std::pair<std::string, std::string>>{
           {"gamma=2", "gamma"},
           {"learning_rat=0.1", "learning_rat"},
           {"scenario.hv_inflow=-1", "scenario.hv_inflow"},
           {"test_mode=safe", "test_mode"},
           {"architecture=gat", "architecture"},
           {"reward_assignment=mine", "reward_assignment"},
           {"scenario.agent_exit_bonus=-3", "scenario.agent_exit_bonus"}}) {
    CAPTURE(set);
    const Outcome r = run_grl_train({"--set", set, "--out", (dir / "out").string()});
    CAPTURE(r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find("'" + key + "'") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out"));
  }
  const Outcome bad = run_grl_train({"--set", "gamma", "--out", (dir / "out").string()});
  CHECK(bad.status == 2);
  CHECK(bad.output.find("expected key=value") != std::string::npos);
  // A value that is not JSON is a string; the effective configuration shows what was set.
  const Outcome shown = run_grl_train({"--set", "loss=huber", "--set", "scenario.hv_inflow=0.25", "--print-config"});
  REQUIRE(shown.status == 0);
  CHECK(shown.output.find("\"loss\": \"huber\"") != std::string::npos);
  CHECK(shown.output.find("\"hv_inflow\": 0.25") != std::string::npos);
}

TEST_CASE("negative counts exit 2, and the message carries the value and the range") {
  check_config_rejected("negative_count", R"({"random_steps": -10})", "random_steps");
  check_config_rejected("negative_warmup", R"({"scenario": {"warmup_steps": -1}})", "scenario.warmup_steps");
  // The message carries the value and the allowed range too.
  const fs::path dir = fresh_dir("cli_message");
  write_text(dir / "c.json", R"({"gamma": 1.5})");
  const Outcome r = run_grl_train({"--config", (dir / "c.json").string(), "--out", (dir / "out").string()});
  CHECK(r.output.find("'gamma' = 1.5") != std::string::npos);
  CHECK(r.output.find("expected a number in [0, 1]") != std::string::npos);
}

TEST_CASE("ramps outside the highway or out of order exit 2") {
  check_config_rejected("ramp_outside", R"({"scenario": {"ramp_positions": [200, 800]}})",
                        "scenario.ramp_positions");
  check_config_rejected("ramp_order", R"({"scenario": {"ramp_positions": [400, 200]}})",
                        "scenario.ramp_positions");
  check_config_rejected("highway_short", R"({"scenario": {"highway_length": 350}})",
                        "scenario.ramp_positions");
}

TEST_CASE("bad flags, unreadable and invalid files exit 2 and write nothing") {
  const fs::path dir = fresh_dir("cli_flags");
  const std::string out = (dir / "out").string();
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"--algo", "ppo"}, {"--episodes", "0"}, {"--test-episodes", "-1"}, {"--preset", "fast"},
           {"--config", (dir / "missing.json").string()}, {"--checkpoint-every", "-1"}, {"--bogus"}}) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--out", out});
    const Outcome r = run_grl_train(a);
    CAPTURE(args[0]);
    CAPTURE(r.output);
    CHECK(r.status == 2);
    CHECK_FALSE(r.output.empty());
    CHECK_FALSE(fs::exists(out));
  }
  write_text(dir / "broken.json", "{\"gamma\": 0.9,");
  const Outcome r = run_grl_train({"--config", (dir / "broken.json").string(), "--out", out});
  CHECK(r.status == 2);
  CHECK(r.output.find("not valid JSON") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("--print-config prints the effective configuration, which reads back unchanged") {
  const fs::path dir = fresh_dir("cli_print");
  const Outcome a = run_grl_train({"--print-config", "--algo", "dqn", "--preset", "reference_code",
                                   "--seed", "9", "--out", (dir / "out").string()});
  REQUIRE(a.status == 0);
  CHECK(a.output.find("\"gamma\": 0.9") != std::string::npos);
  CHECK(a.output.find("\"learning_rate\": 0.001") != std::string::npos);
  CHECK(a.output.find("\"seed\": 9") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out"));
  write_text(dir / "printed.json", a.output);
  const Outcome b = run_grl_train({"--print-config", "--config", (dir / "printed.json").string()});
  REQUIRE(b.status == 0);
  CHECK(b.output == a.output);
}

namespace {

/// A run stopped after one training episode: config.json, train.csv, checkpoint.grl.
fs::path interrupted_run(const std::string& name, const std::string& algo) {
  const fs::path dir = fresh_dir(name);
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const Outcome r = run_grl_train({"--config", (dir / "config.json").string(), "--algo", algo,
                                   "--out", (dir / "run").string(), "--stop-after", "1", "--quiet"});
  REQUIRE_MESSAGE(r.status == 0, r.output);
  REQUIRE(fs::exists(dir / "run" / "checkpoint.grl"));
  return dir / "run";
}

/// Resumes `run` and expects exit 3 with `message`; the run's files stay as they were.
void check_resume_refused(const fs::path& run, const std::string& message) {
  const std::string train_before = slurp(run / "train.csv");
  const std::string meta_before = slurp(run / "meta.json");
  const Outcome r = run_grl_train({"--resume", (run / "checkpoint.grl").string(), "--quiet"});
  CAPTURE(r.output);
  CHECK(r.status == 3);
  CHECK(r.output.find(message) != std::string::npos);
  CHECK(slurp(run / "train.csv") == train_before);
  CHECK(slurp(run / "meta.json") == meta_before);
  CHECK_FALSE(fs::exists(run / "done"));
}

}  // namespace

TEST_CASE("a truncated or corrupted checkpoint exits 3 and changes nothing") {
  const fs::path run = interrupted_run("cli_ckpt", "dqn");
  const fs::path ckpt = run / "checkpoint.grl";
  const std::string good = slurp(ckpt);

  write_text(ckpt, good.substr(0, good.size() / 2));
  check_resume_refused(run, "truncated");

  std::string flipped = good;
  flipped[flipped.size() - 7] ^= 0x10;
  write_text(ckpt, flipped);
  check_resume_refused(run, "checksum mismatch");

  std::string magic = good;
  magic[0] = 'X';
  write_text(ckpt, magic);
  check_resume_refused(run, "bad magic");

  write_text(ckpt, "");
  check_resume_refused(run, "truncated");

  // Restored, the same checkpoint resumes fine.
  write_text(ckpt, good);
  const Outcome r = run_grl_train({"--resume", ckpt.string(), "--quiet"});
  CHECK_MESSAGE(r.status == 0, r.output);
  CHECK(fs::exists(run / "done"));
}

TEST_CASE("a checkpoint of another network or another configuration exits 3") {
  const fs::path run = interrupted_run("cli_ckpt_foreign", "dqn");
  const fs::path ckpt = run / "checkpoint.grl";
  const std::string good = slurp(ckpt);

  // A checkpoint of another network (the dueling head) in this DQN run.
  const fs::path other = interrupted_run("cli_ckpt_other", "dueling_dqn");
  fs::copy_file(other / "checkpoint.grl", ckpt, fs::copy_options::overwrite_existing);
  check_resume_refused(run, "another shape");

  // The run's config.json edited after the checkpoint was written: the key is named.
  write_text(ckpt, good);
  std::string edited = slurp(run / "config.json");
  edited.replace(edited.find("\"gamma\": 0.9"), 12, "\"gamma\": 0.5");
  write_text(run / "config.json", edited);
  check_resume_refused(run, "another configuration than " + (run / "config.json").string() +
                                ": key 'gamma' is 0.9 in the checkpoint, 0.5 in the configuration");
}

TEST_CASE("an output directory holding a run is not overwritten without --force") {
  const fs::path run = interrupted_run("cli_exists", "rule");
  const std::string before = slurp(run / "train.csv");
  const Outcome r = run_grl_train({"--config", (run / "config.json").string(), "--out", run.string()});
  CHECK(r.status == 2);
  CHECK(r.output.find("already holds a run") != std::string::npos);
  CHECK(slurp(run / "train.csv") == before);
  const Outcome bad = run_grl_train({"--resume", (run / "checkpoint.grl").string(), "--seed", "3"});
  CHECK(bad.status == 2);
  CHECK(bad.output.find("--resume continues a run with its own config.json") != std::string::npos);
}
