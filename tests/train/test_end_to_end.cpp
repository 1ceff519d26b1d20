// grl-train end to end on a small SUMO scenario: every agent and baseline produces the
// documented files and columns with finite values, and an interrupted run (by
// --stop-after or by SIGTERM) resumed from its checkpoint produces the same rows as an
// uninterrupted one, also with n-step returns and prioritized replay.

#include "run_program.hpp"
#include "spawn_grl_train.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

using namespace grl_test;

namespace {

const std::vector<std::string> columns{
    "episode", "reward", "reward_intention", "reward_speed", "penalty_lane_change",
    "penalty_collision", "loss", "average_q", "steps", "own_ramp_exits", "wrong_exits",
    "collisions", "actions_left", "actions_straight", "actions_right", "commands_blocked",
    "emergency_brakes", "lane_changes_per_km", "lane_change_reversals", "mean_speed", "epsilon", "wall_seconds"};

std::size_t column(const std::string& name) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  REQUIRE_MESSAGE(it != columns.end(), name);
  return static_cast<std::size_t>(it - columns.begin());
}

double cell_value(const std::string& cell) {
  double v = std::nan("");
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  REQUIRE_MESSAGE(r.ec == std::errc{}, "not a number: '" << cell << "'");
  REQUIRE_MESSAGE(r.ptr == cell.data() + cell.size(), "trailing text in '" << cell << "'");
  return v;
}

/// Checks one CSV + its JSONL twin: header, row count, finite cells, episodes 1..n.
/// `has_loss` / `has_q`: loss and average_q are present (else empty); `has_actions`: grl
/// steered the AVs, so the action shares are present (else empty).
void check_log(const fs::path& run, const std::string& stem, std::size_t rows, bool has_loss,
               bool has_q, bool has_actions = true) {
  CAPTURE(stem);
  const auto lines = lines_of(slurp(run / (stem + ".csv")));
  REQUIRE(lines.size() == rows + 1);
  CHECK(split(lines[0]) == columns);
  const auto jsonl = lines_of(slurp(run / (stem + ".jsonl")));
  REQUIRE(jsonl.size() == rows);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto cells = split(lines[i]);
    REQUIRE(cells.size() == columns.size());
    const auto j = nlohmann::json::parse(jsonl[i - 1]);
    for (std::size_t c = 0; c < cells.size(); ++c) {
      CAPTURE(columns[c]);
      const bool is_share = columns[c].rfind("actions_", 0) == 0;
      const bool may_be_empty = (columns[c] == "loss" && !has_loss) || (columns[c] == "average_q" && !has_q) ||
                                (is_share && !has_actions);
      if (may_be_empty) {
        CHECK(cells[c].empty());
        CHECK(j.at(columns[c]).is_null());
        continue;
      }
      const double v = cell_value(cells[c]);
      CHECK(std::isfinite(v));
      CHECK(j.at(columns[c]).get<double>() == v);  // the JSONL row is the CSV row
    }
    CHECK(cell_value(cells[0]) == static_cast<double>(i));
    CHECK(cell_value(cells[column("steps")]) > 0);
    CHECK(cell_value(cells[column("mean_speed")]) > 0);  // m/s of every vehicle on the road
    CHECK(cell_value(cells[column("lane_changes_per_km")]) >= 0);
    CHECK(cell_value(cells[column("emergency_brakes")]) >= 0);
    if (has_actions) {
      const double shares = cell_value(cells[column("actions_left")]) + cell_value(cells[column("actions_straight")]) +
                            cell_value(cells[column("actions_right")]);
      CHECK(shares == doctest::Approx(1.0));
    } else {
      CHECK(cell_value(cells[column("commands_blocked")]) == 0);
    }
    const double eps = cell_value(cells[column("epsilon")]);
    CHECK(eps >= 0.0);
    CHECK(eps <= 1.0);
    // reward = Σ w·term with the default weights (3, 0.8, 0.05, 0.8).
    const double weighted = 3.0 * cell_value(cells[2]) + 0.8 * cell_value(cells[3]) -
                            0.05 * cell_value(cells[4]) - 0.8 * cell_value(cells[5]);
    CHECK(cell_value(cells[1]) == doctest::Approx(weighted).epsilon(1e-9));
  }
}

void check_run(const std::string& algo) {
  const fs::path dir = fresh_dir("e2e_" + algo);
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const fs::path run = dir / "run";
  const Outcome r = run_grl_train({"--config", (dir / "config.json").string(), "--algo", algo,
                                   "--seed", "3", "--out", run.string()});
  CAPTURE(r.output);
  REQUIRE(r.status == 0);
  for (const char* f : {"config.json", "meta.json", "train.csv", "train.jsonl", "test.csv",
                        "test.jsonl", "checkpoint.grl", "done"})
    CHECK_MESSAGE(fs::exists(run / f), f);
  const bool rule = algo == "rule" || algo == "rule_reference";
  const bool learns = !rule && algo != "always_right" && algo != "random";
  check_log(run, "train", 2, learns, learns, !rule);
  check_log(run, "test", 1, false, learns, !rule);
  if (algo == "always_right") {
    for (const char* stem : {"train.csv", "test.csv"}) {
      const auto lines = lines_of(slurp(run / stem));
      for (std::size_t i = 1; i < lines.size(); ++i) CHECK(cell_value(split(lines[i])[column("actions_right")]) == 1.0);
    }
  }
  if (!rule) {  // the test phase runs under the safety filter (rl_safe), training does not
    CHECK(cell_value(split(lines_of(slurp(run / "train.csv")).at(1))[column("commands_blocked")]) == 0);
    CHECK(cell_value(split(lines_of(slurp(run / "test.csv")).at(1))[column("commands_blocked")]) > 0);
  }

  const auto config = nlohmann::json::parse(slurp(run / "config.json"));
  CHECK(config.at("algo") == algo);
  CHECK(config.at("seed") == 3);
  CHECK(config.at("random_steps") == 50);
  CHECK(config.at("scenario").at("horizon") == 300);
  const auto meta = nlohmann::json::parse(slurp(run / "meta.json"));
  CHECK(meta.at("grl_version") == "0.1.0");
  CHECK(meta.at("seed") == 3);
  CHECK(meta.at("sumo_version").get<std::string>().find("SUMO") == 0);
  CHECK(meta.at("start_time").get<std::string>().size() == 20);
  CHECK(meta.contains("git_commit"));
  CHECK(meta.at("compiler") == nlohmann::json({{"id", GRL_TEST_COMPILER_ID},
                                               {"version", GRL_TEST_COMPILER_VERSION}}));
  CHECK(meta.at("march_native") == static_cast<bool>(GRL_TEST_MARCH_NATIVE));
  const auto done = nlohmann::json::parse(slurp(run / "done"));
  CHECK(done.at("seconds").at("episodes").get<double>() > 0);
  // Not a terminal: one plain line per episode.
  CHECK(r.output.find("train episode 2/2") != std::string::npos);
  CHECK(r.output.find("test episode 1/1") != std::string::npos);
}

void check_same_rows(const fs::path& a, const fs::path& b) {
  for (const char* stem : {"train.csv", "test.csv"}) {
    CAPTURE(stem);
    const auto ra = rows_without_wall(a / stem), rb = rows_without_wall(b / stem);
    CHECK(ra.size() > 1);
    CHECK(ra == rb);
  }
  CHECK(lines_of(slurp(b / "train.jsonl")).size() == lines_of(slurp(a / "train.jsonl")).size());
}

fs::path uninterrupted(const fs::path& dir, const std::vector<std::string>& extra) {
  std::vector<std::string> args{"--config", (dir / "config.json").string(), "--out",
                                (dir / "whole").string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  const Outcome r = run_grl_train(args);
  REQUIRE_MESSAGE(r.status == 0, r.output);
  return dir / "whole";
}

}  // namespace

TEST_CASE("end to end: dqn") { check_run("dqn"); }
TEST_CASE("end to end: double_dqn") { check_run("double_dqn"); }
TEST_CASE("end to end: dueling_dqn") { check_run("dueling_dqn"); }
TEST_CASE("end to end: d3qn") { check_run("d3qn"); }
TEST_CASE("end to end: rule-based baseline") { check_run("rule"); }
TEST_CASE("end to end: rule-based baseline with the reference router") { check_run("rule_reference"); }
TEST_CASE("end to end: always_right baseline") { check_run("always_right"); }
TEST_CASE("end to end: random baseline") { check_run("random"); }

TEST_CASE_TEMPLATE_DEFINE("resume after --stop-after gives the rows of the uninterrupted run", T, resume_case) {
  const std::string algo = T::name();
  CAPTURE(algo);
  const fs::path dir = fresh_dir("e2e_resume_" + algo);
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const std::vector<std::string> common{"--algo", algo, "--episodes", "4", "--test-episodes", "2"};
  const fs::path whole = uninterrupted(dir, common);

  const fs::path part = dir / "part";
  std::vector<std::string> args{"--config", (dir / "config.json").string(), "--out", part.string(),
                                "--quiet", "--stop-after", "2", "--checkpoint-every", "3"};
  args.insert(args.end(), common.begin(), common.end());
  const Outcome first = run_grl_train(args);
  REQUIRE_MESSAGE(first.status == 0, first.output);
  CHECK(lines_of(slurp(part / "train.csv")).size() == 3);
  CHECK_FALSE(fs::exists(part / "done"));
  CHECK_FALSE(fs::exists(part / "test.csv"));
  const Outcome second = run_grl_train({"--resume", (part / "checkpoint.grl").string(), "--quiet"});
  REQUIRE_MESSAGE(second.status == 0, second.output);
  CHECK(fs::exists(part / "done"));
  check_same_rows(whole, part);
  const auto meta = nlohmann::json::parse(slurp(part / "meta.json"));
  CHECK(meta.at("resumed_at").size() == 1);
}

// The random baseline's stream is checkpointed too, so its resumed rows are exact as well.
struct ResumeD3qn { static const char* name() { return "d3qn"; } };
struct ResumeRandom { static const char* name() { return "random"; } };
TEST_CASE_TEMPLATE_INVOKE(resume_case, ResumeD3qn, ResumeRandom);

TEST_CASE("tuned preset with --set: the per-AV set-up runs end to end and is recorded") {
  const fs::path dir = fresh_dir("e2e_tuned");
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const fs::path run = dir / "run";
  const Outcome r = run_grl_train({"--preset", "tuned", "--config", (dir / "config.json").string(), "--set",
                                   "architecture=self_loops", "--set", "test_mode=rl", "--set",
                                   "scenario.agent_exit_bonus=5", "--out", run.string(), "--quiet"});
  REQUIRE_MESSAGE(r.status == 0, r.output);
  const auto config = nlohmann::json::parse(slurp(run / "config.json"));
  CHECK(config.at("preset") == "tuned");
  CHECK(config.at("reward_assignment") == "per_agent");
  CHECK(config.at("architecture") == "self_loops");
  CHECK(config.at("test_mode") == "rl");
  CHECK(config.at("train_mode") == "rl");
  CHECK(config.at("gamma") == 0.99);
  CHECK(config.at("scenario").at("agent_exit_bonus") == 5.0);
  check_log(run, "train", 2, true, true);
  check_log(run, "test", 1, false, true);
  // Tested without the safety filter: nothing is dropped.
  CHECK(cell_value(split(lines_of(slurp(run / "test.csv")).at(1))[column("commands_blocked")]) == 0);

  // grl-probe reads the run back: a header, then 2 ramps x 6 positions x 3 lanes of Q-values.
  const Outcome probe = run_program(GRL_PROBE_EXE, {run.string()});
  REQUIRE_MESSAGE(probe.status == 0, probe.output);
  const auto lines = lines_of(probe.output);
  REQUIRE(lines.size() == 2 + 36);
  CHECK(lines[0].find("d3qn on ramp (tuned, self_loops): 36 hand-built states") == 0);
  CHECK(lines[1].find("Q(left)") != std::string::npos);
  CHECK(lines[2].rfind("ramp 1  x    20 m  lane 0", 0) == 0);  // a label, the greedy action, three Q values
  const auto row = split(lines[2].substr(44), ' ');
  std::vector<std::string> cells;
  for (const auto& c : row)
    if (!c.empty()) cells.push_back(c);
  REQUIRE(cells.size() == 4);
  CHECK((cells[0] == "left" || cells[0] == "straight" || cells[0] == "right"));
  const Outcome baseline = run_program(GRL_PROBE_EXE, {(dir / "nowhere").string()});
  CHECK(baseline.status == 1);
}

TEST_CASE("n-step returns and prioritized replay through --set: the run completes, and resumes exactly") {
  const fs::path dir = fresh_dir("e2e_nstep_per");
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const std::vector<std::string> common{"--set", "n_step=3", "--set", "replay=prioritized", "--episodes", "4",
                                        "--test-episodes", "1"};
  const fs::path whole = uninterrupted(dir, common);
  const auto config = nlohmann::json::parse(slurp(whole / "config.json"));
  CHECK(config.at("n_step") == 3);
  CHECK(config.at("replay") == "prioritized");
  CHECK(config.at("priority_alpha") == 0.6);
  check_log(whole, "train", 4, true, true);
  check_log(whole, "test", 1, false, true);

  // The checkpoint after episode 2 carries the replay and its priorities.
  const fs::path part = dir / "part";
  std::vector<std::string> args{"--config", (dir / "config.json").string(), "--out", part.string(),
                                "--quiet", "--stop-after", "2", "--checkpoint-every", "3"};
  args.insert(args.end(), common.begin(), common.end());
  const Outcome first = run_grl_train(args);
  REQUIRE_MESSAGE(first.status == 0, first.output);
  const Outcome second = run_grl_train({"--resume", (part / "checkpoint.grl").string(), "--quiet"});
  REQUIRE_MESSAGE(second.status == 0, second.output);
  check_same_rows(whole, part);
}

TEST_CASE("SIGTERM ends the episode, checkpoints, and the resumed run equals the uninterrupted one") {
  const fs::path dir = fresh_dir("e2e_sigterm");
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const std::vector<std::string> common{"--algo", "dqn", "--episodes", "12", "--test-episodes", "1",
                                        "--checkpoint-every", "100"};
  const fs::path whole = uninterrupted(dir, common);

  const fs::path part = dir / "part";
  std::vector<std::string> args{GRL_TRAIN_EXE, "--config", (dir / "config.json").string(), "--out",
                                part.string(), "--quiet"};
  args.insert(args.end(), common.begin(), common.end());
  const pid_t pid = spawn_grl_train(args, dir / "part.log");
  // Signal as soon as the first episode is logged: the run is then well inside training.
  wait_for_rows(part / "train.csv", 1);
  REQUIRE(::kill(pid, SIGTERM) == 0);
  int raw = 0;
  REQUIRE(::waitpid(pid, &raw, 0) == pid);
  REQUIRE(WIFEXITED(raw));
  const int status = WEXITSTATUS(raw);
  const auto logged = lines_of(slurp(part / "train.csv")).size() - 1;
  CAPTURE(logged);
  if (status == 0) {
    // The signal came after the last training episode had been checkpointed; nothing to resume.
    MESSAGE("grl-train finished before SIGTERM arrived");
  } else {
    CHECK(status == 128 + SIGTERM);
    CHECK(logged < 12);
    CHECK_FALSE(fs::exists(part / "done"));
    const Outcome resumed = run_grl_train({"--resume", (part / "checkpoint.grl").string(), "--quiet"});
    REQUIRE_MESSAGE(resumed.status == 0, resumed.output);
  }
  check_same_rows(whole, part);
}

TEST_CASE("a diverging run stops with the episode and the quantity, and writes no checkpoint") {
  const fs::path dir = fresh_dir("e2e_diverge");
  std::string config = small_config(dir / "sumo");
  config.replace(config.find("\"random_steps\""), 0, "\"learning_rate\": 1e30, ");
  write_text(dir / "config.json", config);
  const Outcome r = run_grl_train({"--config", (dir / "config.json").string(), "--out",
                                   (dir / "run").string(), "--episodes", "4", "--checkpoint-every", "1"});
  CAPTURE(r.output);
  CHECK(r.status == 1);
  CHECK(r.output.find("training episode 1 (its 300 agent steps") != std::string::npos);
  CHECK(r.output.find("the mean loss is") != std::string::npos);
  CHECK(r.output.find("no checkpoint was written before it") != std::string::npos);
  // The episode's row stays on disk; the non-finite loss is an empty cell.
  const auto lines = lines_of(slurp(dir / "run" / "train.csv"));
  REQUIRE(lines.size() == 2);
  CHECK(split(lines[1])[6].empty());
  CHECK_FALSE(fs::exists(dir / "run" / "checkpoint.grl"));
  CHECK_FALSE(fs::exists(dir / "run" / "done"));
}
