// grl-train on the second scenario of its list, the on-ramp merge: a short D3QN run at hard
// density writes the merge's columns; the three baselines evaluate without a checkpoint at
// every density; what the merge does not have (always_right, rule_reference, the
// reference_code preset, an unknown density) exits 2 naming the key; a checkpoint of one
// scenario is refused by the other (exit 3); --print-config, --export and grl-probe follow
// the scenario.

#include "run_program.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

using namespace grl_test;

namespace {

const std::vector<std::string> merge_columns{
    "episode",          "reward",          "reward_speed",   "reward_merge",   "penalty_collision",
    "penalty_emergency_brake", "penalty_lane_change", "loss", "average_q",    "steps",
    "collisions",       "emergency_brakes", "lane_changes_per_km", "lane_change_reversals", "mean_speed",
    "merge_success",
    "ramp_delay_s",     "throughput_vph",  "actions_keep",   "actions_left",   "actions_right",
    "actions_faster",   "actions_slower",  "commands_blocked", "epsilon",      "wall_seconds"};

/// A small merge configuration: a tiny random phase and replay, short episodes.
std::string small_merge_config(const fs::path& work_dir, const std::string& density) {
  return R"({"scenario_name": "merge", "random_steps": 50, "replay_capacity": 5000, "replay_start_size": 32,
             "batch_size": 8, "target_update_interval": 50, "episodes": 2, "test_episodes": 1,
             "scenario": {"density": ")" +
         density + R"(", "horizon": 400, "work_dir": ")" + work_dir.string() + R"("}})";
}

std::size_t column_of(const std::string& header, const std::string& name) {
  const auto cells = split(header);
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (cells[i] == name) return i;
  FAIL("no column " << name << " in " << header);
  return 0;
}

}  // namespace

TEST_CASE("grl-train --scenario merge --set scenario.density=hard --algo d3qn trains and tests with the merge's columns") {
  const fs::path dir = fresh_dir("merge_d3qn");
  const Outcome r = run_grl_train({"--scenario", "merge", "--set", "scenario.density=hard", "--algo", "d3qn",
                                   "--episodes", "2", "--test-episodes", "2", "--set", "random_steps=50",
                                   "--set", "replay_start_size=32", "--set", "batch_size=8", "--out",
                                   (dir / "run").string(), "--quiet"});
  REQUIRE_MESSAGE(r.status == 0, r.output);
  const auto config = nlohmann::json::parse(slurp(dir / "run" / "config.json"));
  CHECK(config.at("scenario_name") == "merge");
  CHECK(config.at("scenario").at("density") == "hard");
  const auto meta = nlohmann::json::parse(slurp(dir / "run" / "meta.json"));
  CHECK(meta.at("scenario_name") == "merge");
  CHECK_FALSE(meta.contains("num_av"));
  for (const char* log : {"train.csv", "test.csv"}) {
    const auto lines = lines_of(slurp(dir / "run" / log));
    REQUIRE(lines.size() == 3);
    CHECK(split(lines[0]) == merge_columns);
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const auto cells = split(lines[i]);
      REQUIRE(cells.size() == merge_columns.size());
      const double success = std::stod(cells[column_of(lines[0], "merge_success")]);
      CHECK(success >= 0.0);
      CHECK(success <= 1.0);
      CHECK(std::stod(cells[column_of(lines[0], "mean_speed")]) > 0.0);
      CHECK(std::stoll(cells[column_of(lines[0], "steps")]) > 0);
    }
  }
  // grl-probe reads the merge run: its states and the merge's five actions.
  const Outcome probe = run_program(GRL_PROBE_EXE, {(dir / "run").string()});
  REQUIRE_MESSAGE(probe.status == 0, probe.output);
  const auto lines = lines_of(probe.output);
  REQUIRE(lines.size() > 2);
  CHECK(lines[0].find("d3qn on merge (paper, reference)") == 0);
  for (const char* q : {"Q(keep)", "Q(left)", "Q(right)", "Q(faster)", "Q(slower)"})
    CHECK(lines[1].find(q) != std::string::npos);
  // --export names the merge's features and actions.
  const Outcome exported = run_grl_train({"--export", (dir / "run" / "checkpoint.grl").string(), "--npz",
                                          (dir / "net.npz").string(), "--quiet"});
  REQUIRE_MESSAGE(exported.status == 0, exported.output);
  const std::string npz = slurp(dir / "net.npz");
  CHECK(npz.find("\"scenario\": \"merge\"") != std::string::npos);
  CHECK(npz.find("\"to_merge_end\"") != std::string::npos);
  CHECK(npz.find("\"slower\"") != std::string::npos);
}

TEST_CASE("the merge's baselines evaluate without a checkpoint at every density") {
  const fs::path dir = fresh_dir("merge_baselines");
  for (const std::string density : {"easy", "medium", "hard"}) {
    write_text(dir / ("config-" + density + ".json"), small_merge_config(dir / "sumo", density));
    for (const std::string algo : {"rule", "passive", "random"}) {
      CAPTURE(density);
      CAPTURE(algo);
      const fs::path out = dir / (algo + "-" + density);
      const Outcome r = run_grl_train({"--eval", "--algo", algo, "--config", (dir / ("config-" + density + ".json")).string(),
                                       "--episodes", "1", "--out", out.string(), "--quiet"});
      REQUIRE_MESSAGE(r.status == 0, r.output);
      const auto lines = lines_of(slurp(out / "test.csv"));
      REQUIRE(lines.size() == 2);
      CHECK(split(lines[0]) == merge_columns);
      const auto cells = split(lines[1]);
      // SUMO steers rule's AVs: no action is requested; the others request one per AV step.
      const std::string keep = cells[column_of(lines[0], "actions_keep")];
      if (algo == "rule") CHECK(keep.empty());
      if (algo == "passive") CHECK(keep == "1");
      if (algo == "random") CHECK(std::stod(keep) < 0.5);
      CHECK(cells[column_of(lines[0], "collisions")] == "0");
    }
  }
}

namespace {
/// The cells of a test.csv's episode rows, without wall_seconds (the last column).
std::vector<std::vector<std::string>> test_rows(const fs::path& run) {
  std::vector<std::vector<std::string>> rows;
  const auto lines = lines_of(slurp(run / "test.csv"));
  for (std::size_t i = 1; i < lines.size(); ++i) {
    auto cells = split(lines[i]);
    cells.pop_back();
    rows.push_back(cells);
  }
  return rows;
}
}  // namespace

TEST_CASE("test_seeds: every run is tested on the listed traffic, whatever its own seed") {
  const fs::path dir = fresh_dir("merge_test_seeds");
  write_text(dir / "config.json", small_merge_config(dir / "sumo", "hard"));
  auto eval = [&](const std::string& name, const std::string& seed, const std::string& seeds, const std::string& n) {
    const fs::path out = dir / name;
    const Outcome r = run_grl_train({"--eval", "--algo", "rule", "--config", (dir / "config.json").string(), "--seed",
                                     seed, "--set", "test_seeds=" + seeds, "--episodes", n, "--out", out.string(),
                                     "--quiet"});
    REQUIRE_MESSAGE(r.status == 0, r.output);
    return test_rows(out);
  };
  const auto fixed1 = eval("fixed1", "1", "[424242,77]", "2");
  const auto fixed2 = eval("fixed2", "2", "[424242,77]", "2");
  REQUIRE(fixed1.size() == 2);
  CHECK(fixed1 == fixed2);  // LC2013 on the same traffic: the same rows
  // The list's order is the episodes': seed 77 alone gives the second episode's row.
  const auto alone = eval("alone", "1", "[77]", "1");
  REQUIRE(alone.size() == 1);
  CHECK(std::vector(alone[0].begin() + 1, alone[0].end()) == std::vector(fixed1[1].begin() + 1, fixed1[1].end()));
  // Without a list each run seed tests on traffic of its own.
  const auto own1 = eval("own1", "1", "[]", "1");
  const auto own2 = eval("own2", "2", "[]", "1");
  CHECK(own1 != own2);
  // More episodes than seeds: refused before anything runs.
  const Outcome more = run_grl_train({"--eval", "--algo", "rule", "--config", (dir / "config.json").string(), "--set",
                                      "test_seeds=[5]", "--episodes", "2", "--out", (dir / "more").string(), "--quiet"});
  CHECK(more.status == 2);
  CHECK(more.output.find("expected at most 1, the length of test_seeds") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "more" / "test.csv"));
}

TEST_CASE("scenario.av_lane_change_mode=513 lets a passive AV merge by itself, 512 waits for the agent") {
  const fs::path dir = fresh_dir("merge_lane_change_mode");
  write_text(dir / "config.json", small_merge_config(dir / "sumo", "hard"));
  auto merges = [&](const std::string& mode) {
    const fs::path out = dir / ("passive-" + mode);
    const Outcome r = run_grl_train({"--eval", "--algo", "passive", "--config", (dir / "config.json").string(), "--set",
                                     "scenario.av_lane_change_mode=" + mode, "--set", "scenario.horizon=600",
                                     "--episodes", "1", "--out", out.string(), "--quiet"});
    REQUIRE_MESSAGE(r.status == 0, r.output);
    const auto lines = lines_of(slurp(out / "test.csv"));
    REQUIRE(lines.size() == 2);
    const auto cells = split(lines[1]);
    return std::pair{std::stod(cells[column_of(lines[0], "reward_merge")]),
                     std::stod(cells[column_of(lines[0], "lane_changes_per_km")])};
  };
  const auto [merges_512, changes_512] = merges("512");
  const auto [merges_513, changes_513] = merges("513");
  CHECK(changes_512 == 0.0);  // no request, no change: the ramp AVs wait at the lane's end
  CHECK(changes_513 > 0.0);   // LC2013's strategic changes
  CHECK(merges_513 > merges_512);
}

TEST_CASE("what the merge does not have exits 2 naming the key, and writes nothing") {
  const fs::path dir = fresh_dir("merge_refusals");
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  const std::vector<Case> cases{
      {{"--scenario", "merge", "--algo", "always_right"}, "algo 'always_right' is no baseline of scenario 'merge'"},
      {{"--scenario", "merge", "--algo", "rule_reference"}, "algo 'rule_reference' is no baseline of scenario 'merge'"},
      {{"--scenario", "merge", "--preset", "reference_code"}, "preset 'reference_code' does not exist for scenario 'merge'"},
      {{"--scenario", "merge", "--set", "scenario.density=jam"}, "scenario.density"},
      {{"--scenario", "merge", "--set", "scenario.highway_length=300"}, "unknown key 'scenario.highway_length'"},
      {{"--scenario", "junction"}, "--scenario"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--out", (dir / "run").string(), "--quiet"});
    const Outcome r = run_grl_train(args);
    CAPTURE(r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find(c.expected) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "run"));
  }
}

TEST_CASE("--print-config of the merge shows its scenario keys, and a checkpoint of one scenario is refused by the other") {
  const fs::path dir = fresh_dir("merge_checkpoints");
  const Outcome printed = run_grl_train({"--scenario", "merge", "--set", "scenario.density=medium", "--print-config"});
  REQUIRE_MESSAGE(printed.status == 0, printed.output);
  const auto config = nlohmann::json::parse(printed.output);
  CHECK(config.at("scenario_name") == "merge");
  CHECK(config.at("scenario").at("density") == "medium");
  CHECK(config.at("scenario").contains("av_share"));
  CHECK_FALSE(config.at("scenario").contains("ramp_positions"));

  write_text(dir / "ramp.json", small_config(dir / "sumo"));
  const Outcome ramp = run_grl_train({"--config", (dir / "ramp.json").string(), "--episodes", "1",
                                      "--test-episodes", "0", "--out", (dir / "ramp").string(), "--quiet"});
  REQUIRE_MESSAGE(ramp.status == 0, ramp.output);
  write_text(dir / "merge.json", small_merge_config(dir / "sumo", "easy"));
  const Outcome merge = run_grl_train({"--config", (dir / "merge.json").string(), "--episodes", "1",
                                       "--test-episodes", "0", "--out", (dir / "merge").string(), "--quiet"});
  REQUIRE_MESSAGE(merge.status == 0, merge.output);

  // The ramp's checkpoint on the merge, and the merge's on the ramp: another network shape.
  const Outcome a = run_grl_train({"--eval", (dir / "ramp" / "checkpoint.grl").string(), "--scenario", "merge",
                                   "--episodes", "1", "--out", (dir / "a").string(), "--quiet"});
  CHECK_MESSAGE(a.status == 3, a.output);
  CHECK(a.output.find("N=40") != std::string::npos);
  fs::create_directories(dir / "lone");
  fs::copy_file(dir / "merge" / "checkpoint.grl", dir / "lone" / "checkpoint.grl");
  const Outcome b = run_grl_train({"--eval", (dir / "lone" / "checkpoint.grl").string(), "--config",
                                   (dir / "ramp.json").string(), "--out", (dir / "b").string(), "--quiet"});
  CHECK_MESSAGE(b.status == 3, b.output);
  CHECK(b.output.find("shape") != std::string::npos);
}
