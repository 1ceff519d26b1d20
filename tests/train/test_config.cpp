// grl-train's configuration: presets, precedence, JSON round trip, and every rejected value
// named by key, value and range.

#include "config.hpp"
#include "networks.hpp"
#include "scenarios.hpp"

#include <doctest/doctest.h>

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

using namespace grl::train;

namespace {

const grl::sumo::RampScenarioConfig& ramp(const TrainConfig& c) { return scenario_config<grl::sumo::RampScenarioConfig>(c); }

const ConfigLimits limits{std::uint64_t{1} << 33, 2048};  // 8 GiB: host-independent

TrainConfig from_text(const std::string& text, const ConfigOverrides& flags = {}) {
  const json j = parse_config_text(text, "test");
  return make_config(&j, flags, "work", limits);
}

/// The error for `text`; fails the test when the text is accepted.
ConfigError error_of(const std::string& text) {
  try {
    from_text(text);
  } catch (const ConfigError& e) {
    return e;
  }
  FAIL("accepted: " << text);
  return ConfigError("", "");
}

void check_rejected(const std::string& text, const std::string& key,
                    const std::string& must_contain) {
  CAPTURE(text);
  const ConfigError e = error_of(text);
  CHECK(e.key() == key);
  const std::string msg = e.what();
  CAPTURE(msg);
  CHECK(msg.find("'" + key + "'") != std::string::npos);
  CHECK(msg.find(must_contain) != std::string::npos);
}

}  // namespace

TEST_CASE("no file gives the paper preset with D3QN and the run seed everywhere") {
  const TrainConfig c = make_config(nullptr, {}, "w", limits);
  CHECK(c.algo == Algo::d3qn);
  CHECK(c.preset == "paper");
  CHECK(c.agent.learning_rate == 1e-4);
  CHECK(c.agent.gamma == 0.9);
  CHECK(c.agent.batch_size == 32);
  CHECK(c.agent.replay_capacity == 1'000'000);
  CHECK(c.agent.random_steps == 20'000);
  CHECK(c.episodes == 150);
  CHECK(c.test_episodes == 10);
  CHECK(ramp(c).hv_max_speed == doctest::Approx(60.0 / 3.6));
  CHECK(ramp(c).work_dir == "w");
  CHECK(c.seed == 1);
  CHECK(c.agent.seed == 1);
  CHECK(ramp(c).seed == 1);
}

TEST_CASE("reference_code preset: the reference's lr, gamma per algorithm, speeds and HV-HV edges") {
  ConfigOverrides f;
  f.preset = "reference_code";
  f.algo = Algo::dqn;
  const TrainConfig dqn = make_config(nullptr, f, "w", limits);
  CHECK(dqn.agent.learning_rate == 1e-3);
  CHECK(dqn.agent.gamma == 0.9);
  CHECK(ramp(dqn).hv_max_speed == 10.0);
  CHECK(ramp(dqn).hv_hv_edges);
  f.algo = Algo::double_dqn;
  CHECK(make_config(nullptr, f, "w", limits).agent.gamma == 0.99);
  // The preset may come from the file, and the algorithm chosen there decides γ.
  CHECK(from_text(R"({"preset": "reference_code", "algo": "d3qn"})").agent.gamma == 0.99);
}

TEST_CASE("precedence: flags over file over preset") {
  ConfigOverrides f;
  f.seed = 7;
  f.episodes = 3;
  f.test_episodes = 0;
  const TrainConfig c = from_text(
      R"({"seed": 5, "episodes": 9, "test_episodes": 4, "gamma": 0.5, "epsilon": 0.1,
          "scenario": {"seed": 11, "weights": {"collision": 2}}})",
      f);
  CHECK(c.seed == 7);
  CHECK(c.agent.seed == 7);
  CHECK(ramp(c).seed == 7);  // --seed moves the simulator too
  CHECK(c.episodes == 3);
  CHECK(c.test_episodes == 0);
  CHECK(c.agent.gamma == 0.5);
  CHECK(c.agent.epsilon_start == 0.1);
  CHECK(c.agent.epsilon_end == 0.1);  // `epsilon` alone is a constant ε
  CHECK(ramp(c).weights.collision == 2.0);
  CHECK(ramp(c).weights.intention == 3.0);
  // Without --seed, an explicit scenario.seed stays.
  CHECK(ramp(from_text(R"({"seed": 5, "scenario": {"seed": 11}})")).seed == 11);
  CHECK(ramp(from_text(R"({"seed": 5})")).seed == 5);
}

TEST_CASE("to_json and make_config round-trip every value exactly") {
  TrainConfig a = from_text(
      R"({"algo": "dueling_dqn", "learning_rate": 3.3e-5, "loss": "huber", "exploration": "per_agent",
          "replay_capacity": 1e5, "epsilon": 0.25, "epsilon_end": 0.05, "epsilon_decay_steps": 1000,
          "train_mode": "rl_safe", "test_mode": "rl", "reward_assignment": "per_agent",
          "architecture": "self_loops",
          "scenario": {"ramp_positions": [150.5, 333.25], "hv_max_speed": 13.7, "hv_hv_edges": true,
                       "horizon": 77, "work_dir": "/tmp/x", "av_rule_lane_change_mode": 1621,
                       "netconvert": "/opt/netconvert", "agent_exit_bonus": 2.5,
                       "agent_lane_change_cost": 0.75, "agent_hard_brake_cost": 1.25,
                       "min_lane_change_interval": 4.5}})");
  const std::string text = to_json(a).dump();
  const TrainConfig b = from_text(text);
  CHECK(to_json(b).dump() == text);
  CHECK(b.algo == Algo::dueling_dqn);
  CHECK(b.agent.learning_rate == 3.3e-5);
  CHECK(b.agent.loss == grl::LossKind::huber);
  CHECK(b.agent.exploration == grl::ExplorationMode::per_agent);
  CHECK(b.agent.replay_capacity == 100'000);
  CHECK(b.agent.epsilon_end == 0.05);
  CHECK(ramp(b).ramp_positions[1] == 333.25);
  CHECK(ramp(b).hv_max_speed == 13.7);
  CHECK(ramp(b).horizon == 77);
  CHECK(ramp(b).work_dir == "/tmp/x");
  CHECK(ramp(b).av_rule_lane_change_mode == 1621);
  CHECK(ramp(b).netconvert == "/opt/netconvert");
  CHECK(b.train_mode == grl::sumo::ControlMode::rl_safe);
  CHECK(b.test_mode == grl::sumo::ControlMode::rl);
  CHECK(b.reward_assignment == RewardAssignment::per_agent);
  CHECK(architecture_name(b) == "self_loops");
  CHECK(ramp(b).agent_exit_bonus == 2.5);
  CHECK(ramp(b).agent_lane_change_cost == 0.75);
  CHECK(ramp(b).agent_hard_brake_cost == 1.25);
  CHECK(ramp(b).min_lane_change_interval == 4.5);
}

TEST_CASE("defaults: train without, test with the safety filter, team reward, the paper's network") {
  const TrainConfig c = make_config(nullptr, {}, "w", limits);
  CHECK(c.train_mode == grl::sumo::ControlMode::rl);
  CHECK(c.test_mode == grl::sumo::ControlMode::rl_safe);
  CHECK(c.reward_assignment == RewardAssignment::team);
  CHECK(architecture_name(c) == "reference");
  CHECK(ramp(c).agent_exit_bonus == 0.0);
  check_rejected(R"({"train_mode": "rule_based"})", "train_mode", "expected one of rl, rl_safe");
  check_rejected(R"({"reward_assignment": "shared"})", "reward_assignment", "expected one of team, per_agent");
  check_rejected(R"({"architecture": "gat"})", "architecture", "expected one of reference, self_loops");
  check_rejected(R"({"scenario": {"agent_exit_bonus": -1}})", "scenario.agent_exit_bonus", "expected a number >= 0");
  CHECK(ramp(c).agent_lane_change_cost == 0.0);
  CHECK(ramp(c).agent_hard_brake_cost == 0.0);
  check_rejected(R"({"scenario": {"agent_hard_brake_cost": -1}})", "scenario.agent_hard_brake_cost",
                 "expected a number >= 0");
  CHECK(ramp(c).min_lane_change_interval == 0.0);
  check_rejected(R"({"scenario": {"agent_lane_change_cost": -0.5}})", "scenario.agent_lane_change_cost",
                 "expected a number >= 0");
  check_rejected(R"({"scenario": {"min_lane_change_interval": -1}})", "scenario.min_lane_change_interval",
                 "expected a number in [0, 3600]");
}

TEST_CASE("graph_layer: the paper's GCN by default, gat and sage read back, self_loops only with gcn") {
  const TrainConfig d = make_config(nullptr, {}, "w", limits);
  CHECK(graph_layer_name(d) == "gcn");
  CHECK(network_index(d) == Networks::index_of("gcn"));
  CHECK(to_json(d)["graph_layer"] == "gcn");
  for (const char* name : {"gcn", "gat", "sage"}) {
    CAPTURE(name);
    const TrainConfig c = from_text(std::string(R"({"graph_layer": ")") + name + "\"}");
    CHECK(graph_layer_name(c) == name);
    CHECK(architecture_name(c) == "reference");
    CHECK(network_index(c) == Networks::index_of(name));
    CHECK(to_json(c)["graph_layer"] == name);
    CHECK(graph_layer_name(from_text(to_json(c).dump())) == name);
  }
  check_rejected(R"({"graph_layer": "gin"})", "graph_layer", "expected one of gcn, gat, sage, knn_mlp");
  check_rejected(R"({"graph_layer": 1})", "graph_layer", "expected one of gcn, gat, sage, knn_mlp");
  const TrainConfig s = from_text(R"({"graph_layer": "gcn", "architecture": "self_loops"})");
  CHECK(architecture_name(s) == "self_loops");
  CHECK(network_index(s) == Networks::index_of("gcn_self_loops"));
  for (const char* layer : {"gat", "sage"}) {
    CAPTURE(layer);
    const ConfigError e =
        error_of(std::string(R"({"architecture": "self_loops", "graph_layer": ")") + layer + "\"}");
    const std::string msg = e.what();
    CAPTURE(msg);
    CHECK(e.key() == "architecture");
    CHECK(msg.find("'architecture' = \"self_loops\"") != std::string::npos);
    CHECK(msg.find(std::string("'graph_layer' = \"") + layer + "\"") != std::string::npos);
    CHECK(msg.find("no such network") != std::string::npos);
    CHECK(msg.find("gcn (reference, self_loops), gat (reference), sage (reference), knn_mlp (reference)") !=
          std::string::npos);
  }
}

TEST_CASE("knn_mlp serves the merge only: the ramp refuses it, naming the scenarios it serves") {
  const TrainConfig m = from_text(R"({"scenario_name": "merge", "graph_layer": "knn_mlp"})");
  CHECK(network_index(m) == Networks::index_of("knn_mlp"));
  CHECK(network_serves(network_index(m), "merge"));
  CHECK_FALSE(network_serves(network_index(m), "ramp"));
  CHECK(network_serves(Networks::index_of("gcn"), "ramp"));
  const ConfigError e = error_of(R"({"graph_layer": "knn_mlp"})");
  const std::string msg = e.what();
  CAPTURE(msg);
  CHECK(e.key() == "graph_layer");
  CHECK(msg.find("serves only the scenario(s) merge, not scenario 'ramp'") != std::string::npos);
  // Its position column is the merge's x.
  using Merge = entry_named<Scenarios, "merge">::scenario;
  using Arch = entry_named<Networks, "knn_mlp">::architecture;
  using First = std::tuple_element_t<0, grl::Chain<Merge::num_features, float, grl::ForwardOnly,
                                                    Arch::encoder>::layers_tuple>;
  static_assert(Merge::feature_names[First::position_column] == "x");
}

TEST_CASE("the network list: names, the configuration's values and the pairs derive from it") {
  CHECK(Networks::names == std::array<std::string_view, 5>{"gcn", "gcn_self_loops", "gat", "sage", "knn_mlp"});
  CHECK(graph_layer_names == std::array<std::string_view, 4>{"gcn", "gat", "sage", "knn_mlp"});
  CHECK(architecture_names == std::array<std::string_view, 2>{"reference", "self_loops"});
  CHECK(network_index("gcn", "self_loops") == 1);
  CHECK(network_index("sage", "reference") == 3);
  CHECK(network_index("gat", "self_loops") == Networks::size);
  static_assert(std::is_same_v<entry_named<Networks, "gat">::architecture, grl::GatArchitecture>);
  static_assert(std::is_same_v<entry_named<Networks, "gcn_self_loops">::architecture, grl::SelfLoopArchitecture>);
  static_assert(Scenarios::names[0] == "ramp");
  // The run-time dispatch reaches the entry at the index, and only valid indices.
  const auto name_at = [](std::size_t i) {
    return visit_entry<Networks>(i, []<class E>(std::type_identity<E>) { return std::string(E::name); });
  };
  CHECK(name_at(2) == "gat");
  CHECK_THROWS_AS(name_at(Networks::size), std::out_of_range);
}

TEST_CASE("replay and n-step keys: uniform one-step by default, read back exactly, ranges named") {
  const TrainConfig d = make_config(nullptr, {}, "w", limits);
  CHECK(d.replay == ReplayKind::uniform);
  CHECK(d.agent.n_step == 1);
  const TrainConfig a = from_text(
      R"({"replay": "prioritized", "n_step": 5, "priority_alpha": 0.7, "priority_beta": 0.5,
          "priority_beta_steps": 1234, "priority_epsilon": 0.001})");
  const TrainConfig b = from_text(to_json(a).dump());
  CHECK(to_json(b).dump() == to_json(a).dump());
  CHECK(b.replay == ReplayKind::prioritized);
  CHECK(b.agent.n_step == 5);
  CHECK(b.agent.priority_alpha == 0.7);
  CHECK(b.agent.priority_beta == 0.5);
  CHECK(b.agent.priority_beta_steps == 1234);
  CHECK(b.agent.priority_epsilon == 0.001);
  check_rejected(R"({"replay": "ranked"})", "replay", "expected one of uniform, prioritized");
  check_rejected(R"({"n_step": 0})", "n_step", "expected an integer in [1, 100]");
  check_rejected(R"({"priority_alpha": 2})", "priority_alpha", "expected a number in [0, 1]");
  check_rejected(R"({"priority_epsilon": 0})", "priority_epsilon", "expected a number in (0, 1]");
}

TEST_CASE("tuned preset: the paper's scenario, its own test protocol, the learning set-up of the experiments") {
  ConfigOverrides f;
  f.preset = "tuned";
  const TrainConfig t = make_config(nullptr, f, "w", limits);
  const TrainConfig paper = make_config(nullptr, {}, "w", limits);
  CHECK(t.preset == "tuned");
  CHECK(t.reward_assignment == RewardAssignment::per_agent);
  CHECK(ramp(t).agent_exit_bonus == 30.0);
  CHECK(ramp(t).agent_lane_change_cost == 2.0);
  CHECK(ramp(t).agent_hard_brake_cost == 5.0);
  CHECK(t.agent.gamma == 0.99);
  CHECK(t.agent.target_update_tau == 1.0);
  CHECK(t.agent.exploration == grl::ExplorationMode::per_agent);
  CHECK(t.agent.learning_rate == 1e-3);
  // Tested under SUMO's safe-gap execution on the 20 fixed test seeds.
  CHECK(t.test_mode == grl::sumo::ControlMode::rl);
  CHECK(paper.test_mode == grl::sumo::ControlMode::rl_safe);
  REQUIRE(t.test_seeds.size() == 20);
  CHECK(t.test_seeds.front() == 10'001);
  CHECK(t.test_seeds.back() == 10'020);
  CHECK(t.test_episodes == 20);
  CHECK(paper.test_seeds.empty());
  // Everything else is the paper's: the scenario apart from the training-only terms, the
  // schedule, the replay, the training episodes.
  ordered_json jt = to_json(t), jp = to_json(paper);
  for (const char* k : {"preset", "reward_assignment", "gamma", "target_update_tau", "exploration", "learning_rate",
                        "test_mode", "test_seeds", "test_episodes"}) {
    jt.erase(k);
    jp.erase(k);
  }
  for (const char* k : {"agent_exit_bonus", "agent_lane_change_cost", "agent_hard_brake_cost"}) {
    jt["scenario"].erase(k);
    jp["scenario"].erase(k);
  }
  CHECK(jt.dump() == jp.dump());
}

TEST_CASE("test_seeds: empty for the paper presets, the merge's tuned preset's 20 fixed seeds, checked") {
  ConfigOverrides reference;
  reference.preset = "reference_code";
  CHECK(make_config(nullptr, reference, "w", limits).test_seeds.empty());
  CHECK(make_config(nullptr, {}, "w", limits).test_seeds.empty());
  ConfigOverrides merge_tuned;
  merge_tuned.scenario = "merge";
  merge_tuned.preset = "tuned";
  const TrainConfig t = make_config(nullptr, merge_tuned, "w", limits);
  REQUIRE(t.test_seeds.size() == 20);
  CHECK(t.test_seeds.front() == 10'001);
  CHECK(t.test_seeds.back() == 10'020);
  CHECK(t.test_episodes == 20);
  CHECK(t.test_mode == grl::sumo::ControlMode::rl_safe);
  // The merge's tuned: the paper's learning set-up (team reward) learning from step 2000, AVs
  // on lane-change mode 513, 0.5 s steps.
  const TrainConfig paper = make_config(nullptr, {}, "w", limits);
  CHECK(t.reward_assignment == RewardAssignment::team);
  CHECK(t.agent.gamma == paper.agent.gamma);
  CHECK(t.agent.learning_rate == paper.agent.learning_rate);
  CHECK(t.agent.replay_start_size == 2000);
  CHECK(t.agent.random_steps == 2000);
  CHECK(scenario_config<grl::sumo::MergeScenarioConfig>(t).av_lane_change_mode == 513);
  CHECK(scenario_config<grl::sumo::MergeScenarioConfig>(t).step_length == 0.5);
  ConfigOverrides merge_paper;
  merge_paper.scenario = "merge";
  CHECK(make_config(nullptr, merge_paper, "w", limits).test_seeds.empty());
  // Read back exactly, and fewer test episodes than seeds take the first ones.
  const TrainConfig c = from_text(R"({"test_seeds": [7, 3, 2147483646], "test_episodes": 2})");
  CHECK(c.test_seeds == std::vector<std::uint64_t>{7, 3, 2147483646});
  CHECK(from_text(to_json(c).dump()).test_seeds == c.test_seeds);
  check_rejected(R"({"test_seeds": [1, 2], "test_episodes": 3})", "test_episodes",
                 "expected at most 2, the length of test_seeds");
  check_rejected(R"({"test_seeds": [5, 6, 5], "test_episodes": 3})", "test_seeds", "lists seed 5 twice");
  check_rejected(R"({"test_seeds": [-1]})", "test_seeds", "expected an array of integers in [0, 2147483646]");
  check_rejected(R"({"test_seeds": [2147483647]})", "test_seeds", "in [0, 2147483646]");
  check_rejected(R"({"test_seeds": [1.5]})", "test_seeds", "expected an array of integers");
  check_rejected(R"({"test_seeds": 4})", "test_seeds", "expected an array of integers");
  // A training episode's own traffic is no test: the seed of this run's 3rd training episode.
  const std::uint64_t trained = sumo_episode_seed(episode_seed(1, Phase::training, 3));
  check_rejected(R"({"seed": 1, "test_episodes": 1, "test_seeds": [)" + std::to_string(trained) + "]}", "test_seeds",
                 "the SUMO seed of training episode 3 of this run");
  // With one episode fewer the same seed is never trained on.
  CHECK(from_text(R"({"seed": 1, "episodes": 2, "test_episodes": 1, "test_seeds": [)" + std::to_string(trained) +
                  "]}")
            .test_seeds.size() == 1);
}

TEST_CASE("the merge's speed term: the time loss by default, the level on request, others refused") {
  const TrainConfig d = from_text(R"({"scenario_name": "merge"})");
  CHECK(scenario_config<grl::sumo::MergeScenarioConfig>(d).speed_term == grl::sumo::MergeSpeedTerm::loss);
  CHECK(to_json(d)["scenario"]["speed_term"] == "loss");
  const TrainConfig l = from_text(R"({"scenario_name": "merge", "scenario": {"speed_term": "level"}})");
  CHECK(scenario_config<grl::sumo::MergeScenarioConfig>(l).speed_term == grl::sumo::MergeSpeedTerm::level);
  check_rejected(R"({"scenario_name": "merge", "scenario": {"speed_term": "fast"}})", "scenario.speed_term",
                 "expected one of loss, level");
}

TEST_CASE("unknown keys are rejected at every level, naming the allowed keys") {
  check_rejected(R"({"learning_rat": 1e-3})", "learning_rat", "learning_rate");
  check_rejected(R"({"scenario": {"highway": 1}})", "scenario.highway", "highway_length");
  check_rejected(R"({"scenario": {"weights": {"speed": 1}}})", "scenario.weights.speed",
                 "average_speed");
  check_rejected(R"({"scenario": {"mode": "rl"}})", "scenario.mode", "unknown key");
}

TEST_CASE("wrong types are rejected with the value and the expected type") {
  check_rejected(R"({"learning_rate": "fast"})", "learning_rate", "= \"fast\" (string): expected a number > 0");
  check_rejected(R"({"batch_size": 3.5})", "batch_size", "expected an integer in [1, 1048576]");
  check_rejected(R"({"batch_size": true})", "batch_size", "(boolean)");
  check_rejected(R"({"scenario": {"hv_hv_edges": 1}})", "scenario.hv_hv_edges", "expected true or false");
  check_rejected(R"({"scenario": {"ramp_positions": 200}})", "scenario.ramp_positions",
                 "expected an array of two numbers");
  check_rejected(R"({"scenario": {"ramp_positions": [1, 2, 3]}})", "scenario.ramp_positions",
                 "expected an array of two numbers");
  check_rejected(R"({"scenario": 3})", "scenario", "expected a JSON object");
  check_rejected(R"({"loss": "l1"})", "loss", "expected one of squared, huber");
  check_rejected(R"({"algo": "ppo"})", "algo", "expected one of dqn, double_dqn, dueling_dqn, d3qn, rule");
  check_rejected(R"({"scenario": {"work_dir": ""}})", "scenario.work_dir", "expected a directory path");
}

TEST_CASE("out-of-range values are rejected with the value and the range") {
  check_rejected(R"({"learning_rate": 0})", "learning_rate", "= 0 (integer): out of range; expected a number > 0");
  check_rejected(R"({"learning_rate": -1e-3})", "learning_rate", "= -0.001");
  check_rejected(R"({"adam_epsilon": 0})", "adam_epsilon", "expected a number > 0");
  check_rejected(R"({"batch_size": 0})", "batch_size", "= 0 (integer): out of range; expected an integer in [1, 1048576]");
  check_rejected(R"({"epsilon": 1.5})", "epsilon", "expected a number in [0, 1]");
  check_rejected(R"({"epsilon": -0.1})", "epsilon", "expected a number in [0, 1]");
  check_rejected(R"({"epsilon_end": 2})", "epsilon_end", "expected a number in [0, 1]");
  check_rejected(R"({"gamma": 1.01})", "gamma", "= 1.01 (number): out of range; expected a number in [0, 1]");
  check_rejected(R"({"gamma": -0.5})", "gamma", "expected a number in [0, 1]");
  check_rejected(R"({"target_update_tau": 0})", "target_update_tau", "expected a number in (0, 1]");
  check_rejected(R"({"update_interval": 0})", "update_interval", "in [1, ");
  check_rejected(R"({"target_update_interval": -4})", "target_update_interval", "= -4");
  check_rejected(R"({"random_steps": -1})", "random_steps", "in [0, ");
  check_rejected(R"({"episodes": 0})", "episodes", "in [1, ");
  check_rejected(R"({"test_episodes": -1})", "test_episodes", "in [0, ");
  check_rejected(R"({"seed": -3})", "seed", "in [0, ");
  check_rejected(R"({"scenario": {"warmup_steps": -1}})", "scenario.warmup_steps", "in [0, 1000000]");
  check_rejected(R"({"scenario": {"horizon": 0}})", "scenario.horizon", "in [1, ");
  check_rejected(R"({"scenario": {"lane_change_window": -2}})", "scenario.lane_change_window", "= -2");
  check_rejected(R"({"scenario": {"step_length": 0}})", "scenario.step_length", "in [0.001, 10]");
  check_rejected(R"({"scenario": {"hv_inflow": 0}})", "scenario.hv_inflow", "expected a number in [0.01, 1.5]");
  check_rejected(R"({"scenario": {"sensing_range": -1}})", "scenario.sensing_range", "in [0, 1000]");
  check_rejected(R"({"scenario": {"weights": {"collision": -0.8}}})", "scenario.weights.collision", ">= 0");
  check_rejected(R"({"scenario": {"highway_length": 0}})", "scenario.highway_length", "in [50, 20000]");
  check_rejected(R"({"scenario": {"hv_lane_change_mode": 4096}})", "scenario.hv_lane_change_mode",
                 "in [0, 4095]");
  check_rejected(R"({"scenario": {"netconvert": ""}})", "scenario.netconvert", "program name");
}

TEST_CASE("ramps must lie inside the highway in increasing order") {
  const std::string range = "expected 0 < first < second < highway_length (500)";
  check_rejected(R"({"scenario": {"ramp_positions": [400, 200]}})", "scenario.ramp_positions", "[400, 200]");
  check_rejected(R"({"scenario": {"ramp_positions": [200, 200]}})", "scenario.ramp_positions", range);
  check_rejected(R"({"scenario": {"ramp_positions": [200, 600]}})", "scenario.ramp_positions", range);
  check_rejected(R"({"scenario": {"ramp_positions": [-5, 300]}})", "scenario.ramp_positions", range);
  // The highway shrinking under the default ramps is the same fault.
  check_rejected(R"({"scenario": {"highway_length": 300}})", "scenario.ramp_positions",
                 "highway_length (300)");
}

TEST_CASE("replay capacity must fit in memory and hold a batch") {
  // 8 GiB / 2048 B = 4194304 transitions.
  CHECK(from_text(R"({"replay_capacity": 4194304})").agent.replay_capacity == 4194304);
  check_rejected(R"({"replay_capacity": 4194305})", "replay_capacity",
                 "does not fit in memory (2048 B per transition, 8192 MiB of RAM); expected at most 4194304");
  check_rejected(R"({"replay_capacity": 16, "replay_start_size": 8})", "batch_size",
                 "expected at most replay_capacity (16)");
  check_rejected(R"({"replay_capacity": 100})", "replay_start_size", "at most replay_capacity (100)");
  // What the agent would refuse is refused here, by the key, with the same range.
  check_rejected(R"({"replay_capacity": 1, "batch_size": 1, "replay_start_size": 1})", "replay_capacity",
                 "out of range; expected an integer in [2, ");
}

TEST_CASE("a document that is not a JSON object, or not JSON, is rejected") {
  CHECK(std::string(error_of("[1, 2]").what()).find("expected a JSON object") != std::string::npos);
  const ConfigError e = error_of("{\"gamma\": 0.9,");
  CHECK(e.key().empty());
  CHECK(std::string(e.what()).find("not valid JSON") != std::string::npos);
}

TEST_CASE("flags out of range are rejected like file values") {
  ConfigOverrides f;
  f.episodes = 0;
  CHECK_THROWS_WITH_AS(make_config(nullptr, f, "w", limits), doctest::Contains("--episodes 0"), ConfigError);
  f = {};
  f.test_episodes = -2;
  CHECK_THROWS_WITH_AS(make_config(nullptr, f, "w", limits), doctest::Contains("--test-episodes -2"), ConfigError);
  f = {};
  f.preset = "fast";
  CHECK_THROWS_WITH_AS(make_config(nullptr, f, "w", limits), doctest::Contains("'fast'"), ConfigError);
}
