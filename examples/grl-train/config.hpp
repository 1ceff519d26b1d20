#pragma once
// grl-train's configuration: the run's values in one struct, the presets, and the JSON
// mapping with validation. A bad value is rejected before anything is written, with a
// message naming the key, the value and the allowed range.

#include <grl/rl/parameters.hpp>
#include <grl/sumo/ramp_config.hpp>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace grl::train {

using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;

/// A configuration value that cannot be used; grl-train exits with status 2 on it.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string key, const std::string& what)
      : std::runtime_error("config: " + what), key_(std::move(key)) {}
  /// The offending key, dotted for nested ones ("scenario.ramp_positions"); empty when the
  /// whole document is at fault (not JSON, not an object).
  const std::string& key() const noexcept { return key_; }

 private:
  std::string key_;
};

/// The four agents, then the baselines that learn nothing. rule: LC2013 AVs that know their
/// ramp from departure; rule_reference: LC2013 AVs routed by the reference's router (the
/// TorchGRL baseline); always_right: every AV requests "right" every step (what the
/// reference code's AVs effectively do); random: uniform random actions every step.
enum class Algo : std::uint8_t { dqn, double_dqn, dueling_dqn, d3qn, rule, rule_reference, always_right, random };

inline constexpr std::array<std::string_view, 8> algo_names{
    "dqn", "double_dqn", "dueling_dqn", "d3qn", "rule", "rule_reference", "always_right", "random"};

/// The baselines: nothing learns, no checkpointed network.
constexpr bool is_baseline(Algo a) { return a >= Algo::rule; }
/// The baselines in which SUMO's LC2013, not grl, steers the AVs (actions are ignored).
constexpr bool sumo_steers(Algo a) { return a == Algo::rule || a == Algo::rule_reference; }
inline constexpr std::array<std::string_view, 3> preset_names{"paper", "reference_code", "tuned"};

/// Who steers the AVs in a phase where grl does (the agents, always_right, random).
inline constexpr std::array<std::string_view, 2> control_mode_names{"rl", "rl_safe"};

/// Which reward an AV's TD target uses: the team reward (the paper's: every AV is credited
/// with the whole step's reward) or its own share of it (sumo::compute_agent_rewards).
enum class RewardAssignment : std::uint8_t { team, per_agent };
inline constexpr std::array<std::string_view, 2> reward_assignment_names{"team", "per_agent"};

/// The agents' network: the paper's (ReferenceArchitecture) or its graph-blind ablation
/// (SelfLoopArchitecture: the GCN sees only self-loops).
enum class NetworkArchitecture : std::uint8_t { reference, self_loops };
inline constexpr std::array<std::string_view, 2> architecture_names{"reference", "self_loops"};

inline std::string_view to_string(Algo a) { return algo_names[static_cast<std::size_t>(a)]; }

inline std::optional<Algo> parse_algo(std::string_view s) {
  for (std::size_t i = 0; i < algo_names.size(); ++i)
    if (algo_names[i] == s) return static_cast<Algo>(i);
  return std::nullopt;
}

/// Everything a run depends on. `config.json` in the output directory is this struct.
struct TrainConfig {
  Algo algo = Algo::d3qn;
  std::string preset = "paper";
  AgentParameters agent{};
  sumo::RampScenarioConfig scenario{};
  std::int64_t episodes = 150;
  std::int64_t test_episodes = 10;
  /// Control of the AVs while training and testing (ignored by rule / rule_reference, whose
  /// AVs SUMO steers): the paper trains without and tests with the safety filter.
  sumo::ControlMode train_mode = sumo::ControlMode::rl;
  sumo::ControlMode test_mode = sumo::ControlMode::rl_safe;
  RewardAssignment reward_assignment = RewardAssignment::team;
  NetworkArchitecture architecture = NetworkArchitecture::reference;
  /// The run's seed: the agent's streams and every episode's SUMO seed derive from it.
  std::uint64_t seed = 1;
};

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

namespace detail {

/// Shortest round-trip text of a double (messages and logs agree with what was parsed).
inline std::string format_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

inline std::string json_text(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

inline const char* type_name(const json& v) {
  if (v.is_number_integer()) return "integer";
  return v.type_name();
}

/// Reads the keys of one JSON object, checking type and range, and remembers which keys it
/// consumed so that `finish()` can reject the unknown ones (a typo must not be ignored).
class ObjectReader {
 public:
  ObjectReader(const json& obj, std::string prefix) : obj_(obj), prefix_(std::move(prefix)) {
    if (!obj_.is_object())
      throw ConfigError(prefix_.empty() ? std::string{} : prefix_.substr(0, prefix_.size() - 1),
                        (prefix_.empty() ? std::string("the document")
                                         : "key '" + prefix_.substr(0, prefix_.size() - 1) + "'") +
                            " is " + json_text(obj_) + " (" + type_name(obj_) +
                            "); expected a JSON object");
  }

  std::string key_path(std::string_view key) const { return prefix_ + std::string(key); }

  const json* find(std::string_view key) {
    known_.emplace(key);
    const auto it = obj_.find(std::string(key));
    return it == obj_.end() ? nullptr : &*it;
  }

  /// A real number in [lo, hi]; `lo_open` / `hi_open` make that end exclusive.
  bool number(std::string_view key, double& out, double lo, double hi, bool lo_open = false,
              bool hi_open = false) {
    const json* v = find(key);
    if (!v) return false;
    const std::string range = range_text(lo, hi, lo_open, hi_open);
    if (!v->is_number())
      throw bad(key, *v, "expected a number " + range);
    const double x = v->get<double>();
    const bool ok = std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
    if (!ok) throw bad(key, *v, "out of range; expected a number " + range);
    out = x;
    return true;
  }

  /// An integer in [lo, hi]. A float with an integral value (1e6) is accepted.
  template <class Int>
  bool integer(std::string_view key, Int& out, std::int64_t lo, std::int64_t hi) {
    const json* v = find(key);
    if (!v) return false;
    const std::string range = "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!v->is_number()) throw bad(key, *v, "expected an integer " + range);
    if (v->is_number_unsigned()) {
      const auto u = v->get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(hi) || (lo > 0 && u < static_cast<std::uint64_t>(lo)))
        throw bad(key, *v, "out of range; expected an integer " + range);
      out = static_cast<Int>(u);
      return true;
    }
    std::int64_t i = 0;
    if (v->is_number_float()) {
      const double d = v->get<double>();
      if (!std::isfinite(d) || d != std::floor(d))
        throw bad(key, *v, "expected an integer " + range);
      // double(INT64_MAX) rounds up to 2^63, so test against 2^63 itself before converting.
      if (d < static_cast<double>(lo) || d > static_cast<double>(hi) || d >= 0x1p63 || d < -0x1p63)
        throw bad(key, *v, "out of range; expected an integer " + range);
      i = static_cast<std::int64_t>(d);
    } else {
      i = v->get<std::int64_t>();
    }
    if (i < lo || i > hi) throw bad(key, *v, "out of range; expected an integer " + range);
    out = static_cast<Int>(i);
    return true;
  }

  bool boolean(std::string_view key, bool& out) {
    const json* v = find(key);
    if (!v) return false;
    if (!v->is_boolean()) throw bad(key, *v, "expected true or false");
    out = v->get<bool>();
    return true;
  }

  bool string(std::string_view key, std::string& out) {
    const json* v = find(key);
    if (!v) return false;
    if (!v->is_string()) throw bad(key, *v, "expected a string");
    out = v->get<std::string>();
    return true;
  }

  /// One of `choices`; returns its index.
  template <std::size_t K>
  bool choice(std::string_view key, std::size_t& out, const std::array<std::string_view, K>& choices) {
    const json* v = find(key);
    if (!v) return false;
    std::string list;
    for (auto c : choices) list += (list.empty() ? "" : ", ") + std::string(c);
    if (v->is_string()) {
      const auto s = v->get<std::string>();
      for (std::size_t i = 0; i < K; ++i)
        if (choices[i] == s) {
          out = i;
          return true;
        }
    }
    throw bad(key, *v, "expected one of " + list);
  }

  /// Rejects every key that no read asked for, naming the keys that are known here.
  void finish() const {
    for (auto it = obj_.begin(); it != obj_.end(); ++it) {
      if (known_.count(it.key())) continue;
      std::string list;
      for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
      throw ConfigError(key_path(it.key()), "unknown key '" + key_path(it.key()) +
                                                "'; the keys allowed here are: " + list);
    }
  }

  ConfigError bad(std::string_view key, const json& v, const std::string& expected) const {
    return ConfigError(key_path(key), "key '" + key_path(key) + "' = " + json_text(v) + " (" +
                                          type_name(v) + "): " + expected);
  }

 private:
  static std::string range_text(double lo, double hi, bool lo_open, bool hi_open) {
    const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
    if (lo_inf && hi_inf) return "(finite)";
    if (hi_inf) return std::string(lo_open ? "> " : ">= ") + format_number(lo);
    if (lo_inf) return std::string(hi_open ? "< " : "<= ") + format_number(hi);
    return "in " + std::string(lo_open ? "(" : "[") + format_number(lo) + ", " +
           format_number(hi) + (hi_open ? ")" : "]");
  }

  const json& obj_;
  std::string prefix_;
  std::set<std::string, std::less<>> known_;
};

inline constexpr double inf = std::numeric_limits<double>::infinity();
inline constexpr std::int64_t int_max = std::numeric_limits<std::int64_t>::max();
inline constexpr std::array<std::string_view, 2> loss_names{"squared", "huber"};
inline constexpr std::array<std::string_view, 2> exploration_names{"joint", "per_agent"};

inline void read_scenario(const json& obj, sumo::RampScenarioConfig& s) {
  ObjectReader r(obj, "scenario.");
  r.number("highway_length", s.highway_length, 0.0, inf, true);
  if (const json* v = r.find("ramp_positions")) {
    const bool shape = v->is_array() && v->size() == 2 && (*v)[0].is_number() && (*v)[1].is_number();
    if (!shape) throw r.bad("ramp_positions", *v, "expected an array of two numbers");
    s.ramp_positions = {(*v)[0].get<double>(), (*v)[1].get<double>()};
  }
  r.number("ramp_length", s.ramp_length, 0.0, inf, true);
  r.number("highway_speed_limit", s.highway_speed_limit, 0.0, inf, true);
  r.number("ramp_speed_limit", s.ramp_speed_limit, 0.0, inf, true);
  r.number("hv_max_speed", s.hv_max_speed, 0.0, inf, true);
  r.number("av_max_speed", s.av_max_speed, 0.0, inf, true);
  r.number("hv_inflow", s.hv_inflow, 0.0, inf, true);
  r.number("av_inflow", s.av_inflow, 0.0, inf, true);
  r.number("sensing_range", s.sensing_range, 0.0, inf);
  r.boolean("hv_hv_edges", s.hv_hv_edges);
  if (const json* w = r.find("weights")) {
    ObjectReader wr(*w, "scenario.weights.");
    wr.number("intention", s.weights.intention, 0.0, inf);
    wr.number("average_speed", s.weights.average_speed, 0.0, inf);
    wr.number("lane_change", s.weights.lane_change, 0.0, inf);
    wr.number("collision", s.weights.collision, 0.0, inf);
    wr.finish();
  }
  r.number("agent_exit_bonus", s.agent_exit_bonus, 0.0, inf);
  r.integer("lane_change_window", s.lane_change_window, 0, 1'000'000);
  r.integer("warmup_steps", s.warmup_steps, 0, 1'000'000);
  r.integer("horizon", s.horizon, 1, 100'000'000);
  r.number("step_length", s.step_length, 0.0, 10.0, true);
  r.integer("hv_lane_change_mode", s.hv_lane_change_mode, 0, 4095);
  r.integer("av_rule_lane_change_mode", s.av_rule_lane_change_mode, 0, 4095);
  r.integer("seed", s.seed, 0, int_max);
  if (r.string("work_dir", s.work_dir) && s.work_dir.empty())
    throw ConfigError("scenario.work_dir", "key 'scenario.work_dir' = \"\": expected a directory path");
  if (r.string("netconvert", s.netconvert) && s.netconvert.empty())
    throw ConfigError("scenario.netconvert",
                      "key 'scenario.netconvert' = \"\": expected a program name or path");
  r.finish();
  // `mode` is not a key: the loop sets it per phase (rl training, rl_safe test, rule_based
  // for --algo rule), so a configured value could only contradict the algorithm.
}

}  // namespace detail

/// The preset's values for `algo` (docs/semantics.md).
inline TrainConfig preset_config(std::string_view preset, Algo algo) {
  TrainConfig c;
  c.algo = algo;
  c.preset = std::string(preset);
  if (preset == "paper") {
    c.scenario = sumo::paper_preset();
  } else if (preset == "reference_code") {
    c.agent = reference_code_parameters(algo == Algo::dqn);
    c.scenario = sumo::reference_code_preset();
  } else if (preset == "tuned") {
    // The paper's scenario and test protocol; the learning set-up of docs/experiments.md:
    // each AV learns from its own share of the reward plus an exit bonus, with a 10 s
    // horizon (γ = 0.99), a hard target copy every 1000 steps, per-AV ε and Adam at 1e-3.
    c.scenario = sumo::paper_preset();
    c.scenario.agent_exit_bonus = 30.0;
    c.reward_assignment = RewardAssignment::per_agent;
    c.agent.gamma = 0.99;
    c.agent.target_update_tau = 1.0;
    c.agent.exploration = ExplorationMode::per_agent;
    c.agent.learning_rate = 1e-3;
  } else {
    throw ConfigError("preset", "preset '" + std::string(preset) +
                                    "' is unknown; expected paper, reference_code or tuned");
  }
  return c;
}

/// Cross-key checks, run on the final values whatever their source (preset, file, flags).
inline void validate(const TrainConfig& c, const ConfigLimits& limits = {}) {
  using detail::format_number;
  const auto& s = c.scenario;
  const auto& a = c.agent;
  const auto [r0, r1] = s.ramp_positions;
  if (!(std::isfinite(r0) && std::isfinite(r1) && r0 > 0.0 && r0 < r1 && r1 < s.highway_length))
    throw ConfigError("scenario.ramp_positions",
                      "key 'scenario.ramp_positions' = [" + format_number(r0) + ", " +
                          format_number(r1) + "]: expected 0 < first < second < "
                          "scenario.highway_length (" + format_number(s.highway_length) + ")");
  if (a.batch_size > a.replay_capacity)
    throw ConfigError("batch_size", "key 'batch_size' = " + std::to_string(a.batch_size) +
                                        ": expected at most replay_capacity (" +
                                        std::to_string(a.replay_capacity) + ")");
  if (a.replay_start_size > a.replay_capacity)
    throw ConfigError("replay_start_size",
                      "key 'replay_start_size' = " + std::to_string(a.replay_start_size) +
                          ": expected at most replay_capacity (" + std::to_string(a.replay_capacity) + ")");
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
  std::optional<std::uint64_t> seed;
  std::optional<std::int64_t> episodes;
  std::optional<std::int64_t> test_episodes;
};

/// The effective configuration. Precedence: flags > file > preset(algo) > built-in defaults.
/// The preset is chosen first (flag, else the file's "preset", else paper) because its values
/// depend on the algorithm (the reference code's γ differs for DQN). `scenario.seed` follows
/// `seed` unless the file sets it; `scenario.work_dir` is `default_work_dir` unless set.
inline TrainConfig make_config(const json* file, const ConfigOverrides& flags,
                               const std::string& default_work_dir,
                               const ConfigLimits& limits = {}) {
  using namespace detail;
  std::optional<ObjectReader> r;
  if (file) r.emplace(*file, "");

  Algo algo = Algo::d3qn;
  std::size_t idx = 0;
  if (r && r->choice("algo", idx, algo_names)) algo = static_cast<Algo>(idx);
  if (flags.algo) algo = *flags.algo;
  std::string preset = "paper";
  if (r && r->choice("preset", idx, preset_names)) preset = std::string(preset_names[idx]);
  if (flags.preset) preset = *flags.preset;

  TrainConfig c = preset_config(preset, algo);
  c.scenario.work_dir = default_work_dir;
  bool scenario_seed_set = false;
  if (r) {
    auto& a = c.agent;
    r->number("learning_rate", a.learning_rate, 0.0, inf, true);
    r->number("adam_beta1", a.adam_beta1, 0.0, 1.0, false, true);
    r->number("adam_beta2", a.adam_beta2, 0.0, 1.0, false, true);
    r->number("adam_epsilon", a.adam_epsilon, 0.0, inf, true);
    r->number("gamma", a.gamma, 0.0, 1.0);
    if (r->choice("loss", idx, loss_names)) a.loss = static_cast<LossKind>(idx);
    r->number("huber_delta", a.huber_delta, 0.0, inf, true);
    r->integer("batch_size", a.batch_size, 1, 1'000'000);
    r->integer("replay_capacity", a.replay_capacity, 1, int_max);
    r->integer("replay_start_size", a.replay_start_size, 1, int_max);
    r->integer("update_interval", a.update_interval, 1, int_max);
    r->integer("target_update_interval", a.target_update_interval, 1, int_max);
    r->number("target_update_tau", a.target_update_tau, 0.0, 1.0, true);
    r->integer("random_steps", a.random_steps, 0, int_max);
    // `epsilon` is the constant ε of the paper's protocol; a schedule is opt-in.
    if (r->number("epsilon", a.epsilon_start, 0.0, 1.0)) a.epsilon_end = a.epsilon_start;
    r->number("epsilon_end", a.epsilon_end, 0.0, 1.0);
    r->integer("epsilon_decay_steps", a.epsilon_decay_steps, 0, int_max);
    if (r->choice("exploration", idx, exploration_names))
      a.exploration = static_cast<ExplorationMode>(idx);
    if (r->choice("train_mode", idx, control_mode_names)) c.train_mode = static_cast<sumo::ControlMode>(idx);
    if (r->choice("test_mode", idx, control_mode_names)) c.test_mode = static_cast<sumo::ControlMode>(idx);
    if (r->choice("reward_assignment", idx, reward_assignment_names))
      c.reward_assignment = static_cast<RewardAssignment>(idx);
    if (r->choice("architecture", idx, architecture_names))
      c.architecture = static_cast<NetworkArchitecture>(idx);
    r->integer("episodes", c.episodes, 1, 100'000'000);
    r->integer("test_episodes", c.test_episodes, 0, 100'000'000);
    r->integer("seed", c.seed, 0, int_max);
    if (const json* s = r->find("scenario")) {
      detail::read_scenario(*s, c.scenario);
      scenario_seed_set = s->is_object() && s->contains("seed");
    }
    r->finish();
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
  if (!scenario_seed_set) c.scenario.seed = c.seed;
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
  const auto& a = c.agent;
  const auto& s = c.scenario;
  ordered_json j;
  j["algo"] = std::string(to_string(c.algo));
  j["preset"] = c.preset;
  j["learning_rate"] = a.learning_rate;
  j["adam_beta1"] = a.adam_beta1;
  j["adam_beta2"] = a.adam_beta2;
  j["adam_epsilon"] = a.adam_epsilon;
  j["gamma"] = a.gamma;
  j["loss"] = std::string(detail::loss_names[static_cast<std::size_t>(a.loss)]);
  j["huber_delta"] = a.huber_delta;
  j["batch_size"] = a.batch_size;
  j["replay_capacity"] = a.replay_capacity;
  j["replay_start_size"] = a.replay_start_size;
  j["update_interval"] = a.update_interval;
  j["target_update_interval"] = a.target_update_interval;
  j["target_update_tau"] = a.target_update_tau;
  j["random_steps"] = a.random_steps;
  j["epsilon"] = a.epsilon_start;
  j["epsilon_end"] = a.epsilon_end;
  j["epsilon_decay_steps"] = a.epsilon_decay_steps;
  j["exploration"] = std::string(detail::exploration_names[static_cast<std::size_t>(a.exploration)]);
  j["episodes"] = c.episodes;
  j["test_episodes"] = c.test_episodes;
  j["train_mode"] = std::string(control_mode_names[static_cast<std::size_t>(c.train_mode)]);
  j["test_mode"] = std::string(control_mode_names[static_cast<std::size_t>(c.test_mode)]);
  j["reward_assignment"] = std::string(reward_assignment_names[static_cast<std::size_t>(c.reward_assignment)]);
  j["architecture"] = std::string(architecture_names[static_cast<std::size_t>(c.architecture)]);
  j["seed"] = c.seed;
  ordered_json sc;
  sc["highway_length"] = s.highway_length;
  sc["ramp_positions"] = {s.ramp_positions[0], s.ramp_positions[1]};
  sc["ramp_length"] = s.ramp_length;
  sc["highway_speed_limit"] = s.highway_speed_limit;
  sc["ramp_speed_limit"] = s.ramp_speed_limit;
  sc["hv_max_speed"] = s.hv_max_speed;
  sc["av_max_speed"] = s.av_max_speed;
  sc["hv_inflow"] = s.hv_inflow;
  sc["av_inflow"] = s.av_inflow;
  sc["sensing_range"] = s.sensing_range;
  sc["hv_hv_edges"] = s.hv_hv_edges;
  sc["weights"] = {{"intention", s.weights.intention},
                   {"average_speed", s.weights.average_speed},
                   {"lane_change", s.weights.lane_change},
                   {"collision", s.weights.collision}};
  sc["agent_exit_bonus"] = s.agent_exit_bonus;
  sc["lane_change_window"] = s.lane_change_window;
  sc["warmup_steps"] = s.warmup_steps;
  sc["horizon"] = s.horizon;
  sc["step_length"] = s.step_length;
  sc["hv_lane_change_mode"] = s.hv_lane_change_mode;
  sc["av_rule_lane_change_mode"] = s.av_rule_lane_change_mode;
  sc["seed"] = s.seed;
  sc["work_dir"] = s.work_dir;
  sc["netconvert"] = s.netconvert;
  j["scenario"] = std::move(sc);
  return j;
}

}  // namespace grl::train
