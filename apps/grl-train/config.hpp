#pragma once
// grl-train's configuration: the run's values in one struct, the presets, and the JSON
// mapping with validation. A bad value is rejected before anything is written, with a
// message naming the key, the value and the allowed range.

#include "algos.hpp"
#include "config_reader.hpp"
#include "episode_seeds.hpp"
#include "networks.hpp"
#include "scenarios.hpp"

#include <grl/rl/parameters.hpp>
#include <grl/sumo/ramp/validate.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace grl::train {

inline constexpr std::array<std::string_view, 3> preset_names{"paper", "reference_code", "tuned"};

/// Who steers the AVs in a phase where grl does (the agents, always_right, random).
inline constexpr std::array<std::string_view, 2> control_mode_names{"rl", "rl_safe"};

/// Which reward an AV's TD target uses: the team reward (the paper's: every AV is credited
/// with the whole step's reward) or its own share of it (sumo::compute_agent_rewards).
enum class RewardAssignment : std::uint8_t { team, per_agent };
inline constexpr std::array<std::string_view, 2> reward_assignment_names{"team", "per_agent"};

/// How the agents draw their batches: uniformly (the paper's) or by prioritized replay (its
/// α, β and ε are the agent's priority_* keys).
enum class ReplayKind : std::uint8_t { uniform, prioritized };
inline constexpr std::array<std::string_view, 2> replay_names{"uniform", "prioritized"};

/// The largest test seed: SUMO's --seed is an int, and a test seed is given to it as it is.
inline constexpr std::int64_t max_test_seed = 2147483646;

/// Everything a run depends on. `config.json` in the output directory is this struct.
struct TrainConfig {
  Algo algo = Algo::d3qn;
  std::string preset = "paper";
  AgentParameters agent{};
  /// The run's scenario: an index into scenario_names (the list in scenarios.hpp; 0, the
  /// paper's ramp, by default); its configuration is the matching one of `scenarios`.
  std::uint8_t scenario = 0;
  ScenarioConfigs scenarios{};
  std::int64_t episodes = 150;
  std::int64_t test_episodes = 10;
  /// SUMO's seeds of the test episodes, one per episode in order (at least test_episodes of
  /// them). Empty: each test episode's seed derives from the run's seed (episode_seed), so
  /// every training seed is tested on its own traffic (the paper presets). A fixed list tests
  /// every run on the same traffic, none of it seen in training.
  std::vector<std::uint64_t> test_seeds;
  /// Control of the AVs while training and testing (ignored by rule / rule_reference, whose
  /// AVs SUMO steers): the paper trains without and tests with the safety filter.
  sumo::ControlMode train_mode = sumo::ControlMode::rl;
  sumo::ControlMode test_mode = sumo::ControlMode::rl_safe;
  RewardAssignment reward_assignment = RewardAssignment::team;
  /// The agents' network: an entry of the list in networks.hpp, chosen by these two keys (indices
  /// into graph_layer_names and architecture_names; the first of each is the paper's GCN).
  std::uint8_t architecture = 0;
  std::uint8_t graph_layer = 0;
  ReplayKind replay = ReplayKind::uniform;
  /// The run's seed: the agent's streams and every episode's SUMO seed derive from it.
  std::uint64_t seed = 1;
};

/// The field table of a run (grl/core/fields.hpp): the agent's fields at the top level (the
/// reference's flat layout), then the run's own, then the nested scenario. `algo` and
/// `preset` are read before it (the preset's values depend on the algorithm).
template <class C, class Visitor>
  requires std::same_as<std::remove_const_t<C>, TrainConfig>
void for_each_field(C& c, Visitor&& v) {
  using fields::IntRange;
  for_each_field(c.agent, v);
  v.integer("episodes", c.episodes, IntRange{1, 100'000'000});
  v.integer("test_episodes", c.test_episodes, IntRange{0, 100'000'000});
  v.integers("test_seeds", c.test_seeds, IntRange{0, max_test_seed});
  v.choice("train_mode", c.train_mode, control_mode_names);
  v.choice("test_mode", c.test_mode, control_mode_names);
  v.choice("reward_assignment", c.reward_assignment, reward_assignment_names);
  v.choice("architecture", c.architecture, architecture_names);
  v.choice("graph_layer", c.graph_layer, graph_layer_names);
  v.choice("replay", c.replay, replay_names);
  v.integer("seed", c.seed, IntRange::at_least(0));
  visit_entry<Scenarios>(c.scenario, [&]<class S>(std::type_identity<S>) {
    v.nested("scenario", std::get<typename S::config_type>(c.scenarios));
  });
}

/// The configuration of scenario `Config` (one of ScenarioConfigs) in `c`.
template <class Config>
Config& scenario_config(TrainConfig& c) { return std::get<Config>(c.scenarios); }
template <class Config>
const Config& scenario_config(const TrainConfig& c) { return std::get<Config>(c.scenarios); }

/// Calls `f(config)` with every scenario's configuration (the chosen one and the others).
template <class C, class F>
  requires std::same_as<std::remove_const_t<C>, TrainConfig>
void for_each_scenario_config(C& c, F&& f) {
  std::apply([&](auto&... config) { (f(config), ...); }, c.scenarios);
}

inline std::string_view scenario_name(const TrainConfig& c) { return scenario_names.at(c.scenario); }

/// The seed of the chosen scenario's episodes (every episode's SUMO seed derives from it).
inline std::uint64_t scenario_seed(const TrainConfig& c) {
  return visit_entry<Scenarios>(c.scenario, [&]<class S>(std::type_identity<S>) {
    return static_cast<std::uint64_t>(scenario_config<typename S::config_type>(c).seed);
  });
}

inline std::string_view graph_layer_name(const TrainConfig& c) { return graph_layer_names.at(c.graph_layer); }
inline std::string_view architecture_name(const TrainConfig& c) { return architecture_names.at(c.architecture); }
/// The run's entry of the network list (Networks::size for a pair the list lacks).
inline std::size_t network_index(const TrainConfig& c) {
  return network_index(graph_layer_name(c), architecture_name(c));
}

/// Machine facts the validation needs, injectable so tests do not depend on the host.
struct ConfigLimits {
  std::uint64_t memory_bytes = 0;          ///< 0: ask the system
  std::uint64_t bytes_per_transition = 2048;  ///< the 2 KB replay budget per transition
};

inline std::uint64_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

/// The ramp's tuned learning set-up (docs/experiments.md §4): each AV learns from its own
/// share of the reward (plus the scenario's training-only terms, the exit bonus), with a 10 s
/// horizon (γ = 0.99), a hard target copy every 1000 steps, per-AV ε and Adam at 1e-3.
inline void tune_learning(TrainConfig& c, std::type_identity<sumo::RampScenarioConfig>) {
  c.reward_assignment = RewardAssignment::per_agent;
  c.agent.gamma = 0.99;
  c.agent.target_update_tau = 1.0;
  c.agent.exploration = ExplorationMode::per_agent;
  c.agent.learning_rate = 1e-3;
}

/// The merge's tuned learning set-up: the paper's (the team reward; per-AV rewards did no
/// better on the development seeds, docs/experiments.md §10.5–10.6), with learning from the
/// 2000th step: its 0.5 s steps make an episode ≈ 200 steps, and the paper's 20 000 would
/// spend half the 150 episodes on random actions.
inline void tune_learning(TrainConfig& c, std::type_identity<sumo::MergeScenarioConfig>) {
  c.agent.replay_start_size = 2'000;
  c.agent.random_steps = 2'000;
}

/// The preset's values for `algo` on the scenario at `scenario` (docs/semantics.md).
inline TrainConfig preset_config(std::string_view preset, Algo algo, std::size_t scenario = 0) {
  TrainConfig c;
  c.algo = algo;
  c.preset = std::string(preset);
  c.scenario = static_cast<std::uint8_t>(scenario);
  if (preset != "paper" && preset != "reference_code" && preset != "tuned")
    throw ConfigError("preset", "preset '" + std::string(preset) +
                                    "' is unknown; expected paper, reference_code or tuned");
  visit_entry<Scenarios>(scenario, [&]<class S>(std::type_identity<S>) {
    const auto& presets = S::options::presets;
    std::string names;
    bool known = false;
    for (const auto p : presets) {
      names += (names.empty() ? "" : ", ") + std::string(p);
      known = known || p == preset;
    }
    if (!known)
      throw ConfigError("preset", "preset '" + std::string(preset) + "' does not exist for scenario '" +
                                      std::string(S::name) + "'; expected one of " + names);
    scenario_config<typename S::config_type>(c) = S::options::preset(preset);
    c.test_seeds = S::options::test_seeds(preset);
    if (!c.test_seeds.empty()) c.test_episodes = static_cast<std::int64_t>(c.test_seeds.size());
    if (preset == "tuned") c.test_mode = S::options::tuned_test_mode;
  });
  if (preset == "reference_code") c.agent = reference_code_parameters(algo == Algo::dqn);
  if (preset == "tuned")
    visit_entry<Scenarios>(scenario, [&]<class S>(std::type_identity<S>) {
      tune_learning(c, std::type_identity<typename S::config_type>{});
    });
  return c;
}

/// A fixed test set: a seed per test episode, each once, none a training episode's.
inline void validate_test_seeds(const TrainConfig& c) {
  const auto& seeds = c.test_seeds;
  if (seeds.empty()) return;
  if (c.test_episodes > static_cast<std::int64_t>(seeds.size()))
    throw ConfigError("test_episodes", "key 'test_episodes' = " + std::to_string(c.test_episodes) +
                                           ": expected at most " + std::to_string(seeds.size()) +
                                           ", the length of test_seeds (one seed per test episode)");
  std::vector<std::uint64_t> sorted = seeds;
  std::sort(sorted.begin(), sorted.end());
  if (const auto twice = std::adjacent_find(sorted.begin(), sorted.end()); twice != sorted.end())
    throw ConfigError("test_seeds", "key 'test_seeds' lists seed " + std::to_string(*twice) +
                                        " twice; expected each test episode on its own traffic");
  // The SUMO seeds of this run's training episodes: a test on one of them would test on
  // traffic the agents learnt from.
  for (std::int64_t e = 1; e <= c.episodes; ++e) {
    const std::uint64_t trained = sumo_episode_seed(episode_seed(scenario_seed(c), Phase::training, e));
    if (std::binary_search(sorted.begin(), sorted.end(), trained))
      throw ConfigError("test_seeds", "key 'test_seeds' holds " + std::to_string(trained) +
                                          ", the SUMO seed of training episode " + std::to_string(e) +
                                          " of this run; expected test seeds no training episode uses");
  }
}

/// The library's validators (ranges and cross-key checks of the agent's parameters and the
/// scenario), then what only this machine decides: whether the replay fits in memory. Run on
/// the final values whatever their source (preset, file, flags).
inline void validate(const TrainConfig& c, const ConfigLimits& limits = {}) {
  try {
    grl::validate(c.agent);
  } catch (const ParameterError& e) {
    throw config_error(e);
  }
  visit_entry<Scenarios>(c.scenario, [&]<class S>(std::type_identity<S>) {
    try {
      validate(scenario_config<typename S::config_type>(c));
    } catch (const ParameterError& e) {
      throw config_error(e, "scenario.");
    }
    if (!is_baseline(c.algo)) return;
    std::string names;
    bool known = false;
    for (const Algo a : S::options::baselines) {
      names += (names.empty() ? "" : ", ") + std::string(to_string(a));
      known = known || a == c.algo;
    }
    if (!known)
      throw ConfigError("algo", "algo '" + std::string(to_string(c.algo)) + "' is no baseline of scenario '" +
                                    std::string(S::name) + "'; its baselines are " + names);
  });
  // Only the pairs of the network list exist (self_loops, say, is the GCN's graph-blind
  // ablation: attention already weighs the node itself and SAGE has a root weight for it).
  if (network_index(c) == Networks::size)
    throw ConfigError("architecture", "key 'architecture' = \"" + std::string(architecture_name(c)) +
                                          "\" with key 'graph_layer' = \"" + std::string(graph_layer_name(c)) +
                                          "\": no such network; expected one of the graph layers with their "
                                          "architectures " + network_choices());
  if (!network_serves(network_index(c), scenario_name(c)))
    throw ConfigError("graph_layer", "key 'graph_layer' = \"" + std::string(graph_layer_name(c)) +
                                         "\" serves only the scenario(s) " + network_scenarios(network_index(c)) +
                                         ", not scenario '" + std::string(scenario_name(c)) + "'");
  validate_test_seeds(c);
  const auto& a = c.agent;
  if (a.replay_start_size > a.replay_capacity)  // the library allows it; a training run would never learn
    throw ConfigError("replay_start_size",
                      "key 'replay_start_size' = " + std::to_string(a.replay_start_size) +
                          ": expected at most replay_capacity (" + std::to_string(a.replay_capacity) +
                          "), or no update ever runs");
  const std::uint64_t memory = limits.memory_bytes ? limits.memory_bytes : physical_memory_bytes();
  const std::uint64_t per = limits.bytes_per_transition;
  const std::uint64_t max_capacity = per ? memory / per : memory;
  if (static_cast<std::uint64_t>(a.replay_capacity) > max_capacity)
    throw ConfigError("replay_capacity",
                      "key 'replay_capacity' = " + std::to_string(a.replay_capacity) +
                          ": does not fit in memory (" + std::to_string(per) + " B per transition, " +
                          std::to_string(memory >> 20) + " MiB of RAM); expected at most " +
                          std::to_string(max_capacity));
}

/// Overrides given on the command line; they win over the file and the preset.
struct ConfigOverrides {
  std::optional<Algo> algo;
  std::optional<std::string> preset;
  std::optional<std::string> scenario;  ///< --scenario: a name of scenario_names
  std::optional<std::uint64_t> seed;
  std::optional<std::int64_t> episodes;
  std::optional<std::int64_t> test_episodes;
};

/// The effective configuration. Precedence: flags > file > preset(algo) > built-in defaults.
/// The preset and the scenario are chosen first (flag, else the file's "preset" /
/// "scenario_name", else paper / ramp) because the preset's values depend on the algorithm
/// (the reference code's γ differs for DQN) and on the scenario (its own keys). `scenario.seed` follows
/// `seed` unless the file sets it; `scenario.work_dir` is `default_work_dir` unless set.
inline TrainConfig make_config(const json* file, const ConfigOverrides& flags,
                               const std::string& default_work_dir,
                               const ConfigLimits& limits = {}) {
  std::optional<detail::ObjectReader> r;
  if (file) r.emplace(*file, "");

  Algo algo = Algo::d3qn;
  std::size_t idx = 0;
  if (r && r->choice("algo", idx, algo_names)) algo = static_cast<Algo>(idx);
  if (flags.algo) algo = *flags.algo;
  std::string preset = "paper";
  if (r && r->choice("preset", idx, preset_names)) preset = std::string(preset_names[idx]);
  if (flags.preset) preset = *flags.preset;
  std::size_t scenario = 0;
  if (r) r->choice("scenario_name", scenario, scenario_names);
  if (flags.scenario) {
    scenario = Scenarios::index_of(*flags.scenario);
    if (scenario == Scenarios::size) {
      std::string names;
      for (const auto n : scenario_names) names += (names.empty() ? "" : ", ") + std::string(n);
      throw ConfigError("scenario_name", "--scenario " + *flags.scenario + ": no such scenario; expected one of " + names);
    }
  }

  TrainConfig c = preset_config(preset, algo, scenario);
  for_each_scenario_config(c, [&](auto& s) { s.work_dir = default_work_dir; });
  bool scenario_seed_set = false;
  if (r) {
    for_each_field(c, detail::JsonFieldReader(*r));
    r->finish();
    // `epsilon` is the constant ε of the paper's protocol; a schedule is opt-in.
    if (r->has("epsilon") && !r->has("epsilon_end")) c.agent.epsilon_end = c.agent.epsilon_start;
    scenario_seed_set = file->contains("scenario") && (*file)["scenario"].contains("seed");
  }
  if (flags.seed) {
    c.seed = *flags.seed;
    scenario_seed_set = false;  // --seed N moves the whole run, the simulator included
  }
  if (flags.episodes) {
    if (*flags.episodes < 1)
      throw ConfigError("episodes", "--episodes " + std::to_string(*flags.episodes) +
                                        ": expected an integer >= 1");
    c.episodes = *flags.episodes;
  }
  if (flags.test_episodes) {
    if (*flags.test_episodes < 0)
      throw ConfigError("test_episodes", "--test-episodes " + std::to_string(*flags.test_episodes) +
                                             ": expected an integer >= 0");
    c.test_episodes = *flags.test_episodes;
  }
  c.agent.seed = c.seed;
  if (!scenario_seed_set) for_each_scenario_config(c, [&](auto& s) { s.seed = c.seed; });
  validate(c, limits);
  return c;
}

/// Parses `text` as JSON; a syntax error becomes a ConfigError naming the position.
inline json parse_config_text(const std::string& text, const std::string& source) {
  // A config is a few levels deep; a deeper document is refused while parsing, before
  // anything recursive (dump, destruction) could overflow the stack on it.
  constexpr int max_depth = 16;
  const json::parser_callback_t limit_depth = [&](int depth, json::parse_event_t, json&) {
    if (depth > max_depth)
      throw ConfigError("", source + " nests deeper than " + std::to_string(max_depth) +
                                " levels; a grl-train config is a flat object with one nested 'scenario'");
    return true;
  };
  try {
    return json::parse(text, limit_depth);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers like 1e400
    throw ConfigError("", source + " is not valid JSON: " + e.what());
  }
}

/// The effective configuration as JSON, in a stable key order; `make_config` reads it back
/// to the same values (numbers are printed round-trip exact).
inline ordered_json to_json(const TrainConfig& c) {
  ordered_json j;
  j["algo"] = std::string(to_string(c.algo));
  j["preset"] = c.preset;
  j["scenario_name"] = std::string(scenario_name(c));
  for_each_field(c, detail::JsonFieldWriter(j));
  return j;
}

}  // namespace grl::train
