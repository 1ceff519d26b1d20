// grl-train end to end on a small SUMO scenario: every agent and the baseline produce the
// files and columns issue 6 names with finite values, and an interrupted run (by
// --stop-after or by SIGTERM) resumed from its checkpoint produces the same rows as an
// uninterrupted one.

#include "run_program.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

using namespace grl_test;

namespace {

const std::vector<std::string> columns{
    "episode", "reward", "reward_intention", "reward_speed", "penalty_lane_change",
    "penalty_collision", "loss", "average_q", "steps", "own_ramp_exits", "wrong_exits",
    "collisions", "epsilon", "wall_seconds"};

double cell_value(const std::string& cell) {
  double v = std::nan("");
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  REQUIRE_MESSAGE(r.ec == std::errc{}, "not a number: '" << cell << "'");
  REQUIRE_MESSAGE(r.ptr == cell.data() + cell.size(), "trailing text in '" << cell << "'");
  return v;
}

/// Checks one CSV + its JSONL twin: header, row count, finite cells, episodes 1..n.
/// `learned`: loss and average_q are present (else loss must be empty).
void check_log(const fs::path& run, const std::string& stem, std::size_t rows, bool has_loss,
               bool has_q) {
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
      const bool may_be_empty = (columns[c] == "loss" && !has_loss) || (columns[c] == "average_q" && !has_q);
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
    CHECK(cell_value(cells[8]) > 0);  // steps
    const double eps = cell_value(cells[12]);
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
  check_log(run, "train", 2, !rule, !rule);
  check_log(run, "test", 1, false, !rule);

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

/// The rows without wall_seconds (the only column that may differ between runs).
std::vector<std::string> rows_without_wall(const fs::path& csv) {
  std::vector<std::string> out;
  for (const auto& l : lines_of(slurp(csv))) out.push_back(l.substr(0, l.rfind(',')));
  return out;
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

TEST_CASE("resume after --stop-after gives the rows of the uninterrupted run") {
  const fs::path dir = fresh_dir("e2e_resume");
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const std::vector<std::string> common{"--algo", "d3qn", "--episodes", "4", "--test-episodes", "2"};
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
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  REQUIRE(::posix_spawn(&pid, GRL_TRAIN_EXE, nullptr, nullptr, argv.data(), environ) == 0);
  // Signal as soon as the first episode is logged: the run is then well inside training.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (lines_of(slurp(part / "train.csv")).size() < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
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
