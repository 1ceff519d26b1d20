// grl-train --eval and --trajectories: a trained checkpoint evaluated into a new directory
// gives the run's own test rows and leaves the run untouched; baselines evaluate without a
// checkpoint; trajectories hold SUMO's FCD output and one actions.csv row per AV and step;
// bad input exits 2 (or 3 for a checkpoint of another agent) and writes nothing.

#include "run_program.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <map>
#include <utility>
#include <string>
#include <vector>

using namespace grl_test;

namespace {

/// Every file below dir with its contents, to prove a directory unchanged.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return files;
}

/// A trained D3QN run with two test episodes (its checkpoint is what --eval reads).
fs::path trained_run(const fs::path& dir) {
  std::string config = small_config(dir / "sumo");
  config.replace(config.find("\"test_episodes\": 1"), 18, "\"test_episodes\": 2");
  write_text(dir / "config.json", config);
  const Outcome r = run_grl_train({"--config", (dir / "config.json").string(), "--out", (dir / "run").string(),
                                   "--quiet"});
  REQUIRE_MESSAGE(r.status == 0, r.output);
  return dir / "run";
}

/// (time, vehicle) -> lane id of every vehicle in an fcd.xml (SUMO writes one element a line).
std::map<std::pair<std::string, std::string>, std::string> fcd_lanes(const std::string& fcd) {
  std::map<std::pair<std::string, std::string>, std::string> lanes;
  auto attr = [](const std::string& line, const std::string& name) {
    const auto at = line.find(" " + name + "=\"");
    if (at == std::string::npos) return std::string();
    const auto begin = at + name.size() + 3;
    return line.substr(begin, line.find('"', begin) - begin);
  };
  std::string time;
  for (const auto& line : lines_of(fcd)) {
    if (line.find("<timestep ") != std::string::npos) time = attr(line, "time");
    if (line.find("<vehicle ") != std::string::npos) lanes[{time, attr(line, "id")}] = attr(line, "lane");
  }
  return lanes;
}

}  // namespace

TEST_CASE("--eval of a checkpoint gives the run's test rows in a new directory and leaves the run as it was") {
  const fs::path dir = fresh_dir("eval_checkpoint");
  const fs::path run = trained_run(dir);
  const auto before = snapshot(run);
  const Outcome r = run_grl_train({"--eval", (run / "checkpoint.grl").string(), "--out", (dir / "eval").string(),
                                   "--quiet"});
  REQUIRE_MESSAGE(r.status == 0, r.output);
  CHECK(snapshot(run) == before);
  for (const char* f : {"config.json", "meta.json", "test.csv", "test.jsonl", "done"})
    CHECK_MESSAGE(fs::exists(dir / "eval" / f), f);
  CHECK_FALSE(fs::exists(dir / "eval" / "train.csv"));
  const auto rows = rows_without_wall(dir / "eval" / "test.csv");
  CHECK(rows.size() == 3);
  CHECK(rows == rows_without_wall(run / "test.csv"));
  const auto config = nlohmann::json::parse(slurp(dir / "eval" / "config.json"));
  CHECK(config.at("algo") == "d3qn");
  CHECK(config.at("scenario").at("work_dir") == "sumo");  // relative to the evaluation's --out
  CHECK(fs::exists(dir / "eval" / "sumo"));
  const auto meta = nlohmann::json::parse(slurp(dir / "eval" / "meta.json"));
  CHECK(meta.at("evaluates") == fs::absolute(run / "checkpoint.grl").string());

  SUBCASE("--episodes, --seed and --mode choose the evaluation's episodes") {
    const Outcome other = run_grl_train({"--eval", (run / "checkpoint.grl").string(), "--out",
                                         (dir / "eval_rl").string(), "--episodes", "1", "--seed", "9", "--mode", "rl",
                                         "--quiet"});
    REQUIRE_MESSAGE(other.status == 0, other.output);
    const auto lines = lines_of(slurp(dir / "eval_rl" / "test.csv"));
    REQUIRE(lines.size() == 2);
    CHECK(lines[1] != rows_without_wall(run / "test.csv")[1]);
    const auto c = nlohmann::json::parse(slurp(dir / "eval_rl" / "config.json"));
    CHECK(c.at("test_mode") == "rl");
    CHECK(c.at("seed") == 9);
    CHECK(split(lines[1])[15] == "0");  // commands_blocked: no safety filter under rl
  }
}

TEST_CASE("--trajectories writes SUMO's FCD output and the actions of every AV that could act, per step") {
  const fs::path dir = fresh_dir("eval_trajectories");
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const Outcome r = run_grl_train({"--config", (dir / "config.json").string(), "--algo", "always_right", "--eval",
                                   "--out", (dir / "eval").string(), "--episodes", "2", "--trajectories", "--quiet"});
  REQUIRE_MESSAGE(r.status == 0, r.output);
  for (int e = 1; e <= 2; ++e) {
    const fs::path ep = dir / "eval" / ("episode-" + std::to_string(e));
    CAPTURE(ep);
    const std::string fcd = slurp(ep / "fcd.xml");
    CHECK(fcd.find("<fcd-export") != std::string::npos);
    CHECK(fcd.find("</fcd-export>") != std::string::npos);  // closed when the next episode loaded
    CHECK(fcd.find("id=\"av_") != std::string::npos);
    const auto lines = lines_of(slurp(ep / "actions.csv"));
    REQUIRE(lines.size() > 1);
    CHECK(lines[0] == "step,time,slot,vehicle,requested,applied,lane_before,lane_after,outcome");
    const auto test = split(lines_of(slurp(dir / "eval" / "test.csv")).at(static_cast<std::size_t>(e)));
    long dropped = 0, last_step = 0, on_normal_lanes = 0;
    const auto lanes = fcd_lanes(fcd);
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const auto cells = split(lines[i]);
      REQUIRE(cells.size() == 9);
      CHECK(std::stoi(cells[2]) >= 20);          // AV slots only
      CHECK(cells[3].rfind("av_", 0) == 0);      // ...holding AVs
      CHECK(cells[4] == "2");                    // always_right
      dropped += cells[5] == "0";
      last_step = std::stol(cells[0]);
      const int before = std::stoi(cells[6]), after = std::stoi(cells[7]);
      CHECK((after == -1 || (after >= 0 && after <= 2)));
      CHECK((before >= 0 && before <= 2));
      // The row's time is the FCD timestep of the state the action was chosen in.
      const auto it = lanes.find({cells[1], cells[3]});
      REQUIRE_MESSAGE(it != lanes.end(), "no FCD entry for " << cells[3] << " at " << cells[1]);
      if (it->second.rfind(":", 0) != 0) {  // inside a junction the lane index is the last edge's
        ++on_normal_lanes;
        CHECK(it->second.substr(it->second.rfind('_') + 1) == cells[6]);
      }
    }
    CHECK(on_normal_lanes > 0);
    CHECK(last_step == std::stol(test[8]));      // one block of rows per agent step
    CHECK(dropped == std::stol(test[15]));       // the dropped rows are the blocked commands
  }
}

TEST_CASE("a baseline evaluates without a checkpoint, an agent needs one") {
  const fs::path dir = fresh_dir("eval_baseline");
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const Outcome rule = run_grl_train({"--config", (dir / "config.json").string(), "--algo", "rule", "--eval",
                                      "--out", (dir / "rule").string(), "--episodes", "1"});
  REQUIRE_MESSAGE(rule.status == 0, rule.output);
  CHECK(lines_of(slurp(dir / "rule" / "test.csv")).size() == 2);
  // The progress counts the evaluation's own episodes (not after the configuration's training).
  CHECK(rule.output.find("test episode 1/1") != std::string::npos);
  CHECK(rule.output.find("eta 0:00:00") != std::string::npos);
  const Outcome agent = run_grl_train({"--config", (dir / "config.json").string(), "--algo", "dqn", "--eval",
                                       "--out", (dir / "dqn").string()});
  CHECK(agent.status == 2);
  CHECK(agent.output.find("--eval needs its checkpoint") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "dqn"));
}

TEST_CASE("bad --eval input exits 2, a checkpoint of another agent 3, and nothing is written") {
  const fs::path dir = fresh_dir("eval_errors");
  const fs::path run = trained_run(dir);
  const std::string ckpt = (run / "checkpoint.grl").string();
  struct Case {
    std::vector<std::string> args;
    int status;
    std::string says;
  };
  const std::vector<Case> cases{
      {{"--eval", (dir / "missing.grl").string(), "--out", (dir / "e1").string()}, 2, "no such checkpoint file"},
      {{"--eval", ckpt}, 2, "give it with --out"},
      {{"--eval", ckpt, "--out", run.string()}, 2, "never touches the training run"},
      {{"--eval", ckpt, "--out", (dir / "e2").string(), "--test-episodes", "3"}, 2, "--episodes N"},
      {{"--eval", ckpt, "--out", (dir / "e3").string(), "--resume", ckpt}, 2, "do not go together"},
      {{"--mode", "rl", "--out", (dir / "e4").string()}, 2, "--mode goes with --eval"},
      {{"--eval", ckpt, "--out", (dir / "e5").string(), "--algo", "dueling_dqn"}, 3, "target rule"},
      {{"--eval", ckpt, "--out", (dir / "e8").string(), "--algo", "dqn"}, 3, "another shape"},
      {{"--eval", ckpt, "--out", (dir / "e6").string(), "--set", "architecture=self_loops"}, 3, "differs"},
      {{"--eval", ckpt, "--out", (dir / "e7").string(), "--set", "scenario.sumo_options=[\"--seed\", \"4\"]"}, 2,
       "sumo_options[0]"},
  };
  const auto before = snapshot(run);
  for (const auto& c : cases) {
    CAPTURE(c.says);
    const Outcome r = run_grl_train(c.args);
    CAPTURE(r.output);
    CHECK(r.status == c.status);
    CHECK(r.output.find(c.says) != std::string::npos);
  }
  for (const char* d : {"e1", "e2", "e3", "e4", "e5", "e6", "e7", "e8"}) {
    CAPTURE(d);
    CHECK_FALSE(fs::exists(dir / d / "test.csv"));
  }
  CHECK(snapshot(run) == before);
}

TEST_CASE("scenario.sumo_options reach SUMO at every load") {
  const fs::path dir = fresh_dir("eval_sumo_options");
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const fs::path summary = dir / "summary.xml";
  const Outcome r = run_grl_train({"--config", (dir / "config.json").string(), "--algo", "rule", "--eval", "--out",
                                   (dir / "eval").string(), "--episodes", "1", "--quiet", "--set",
                                   "scenario.sumo_options=[\"--summary-output\", \"" + summary.string() + "\"]"});
  REQUIRE_MESSAGE(r.status == 0, r.output);
  CHECK(slurp(summary).find("<summary") != std::string::npos);
  const auto config = nlohmann::json::parse(slurp(dir / "eval" / "config.json"));
  CHECK(config.at("scenario").at("sumo_options") == nlohmann::json::array({"--summary-output", summary.string()}));
}
