#pragma once
// The SUMO adapter: the two-off-ramp highway as a GraphEnvironment (docs/architecture.md).
// Each step: AV lane-change actions -> Simulation::step -> the VehicleTracker reads the new
// state -> graph tensors and the four reward terms. The back end is a template parameter; this
// header includes no SUMO header: include <grl/sumo/ramp_env.hpp> (libsumo) or
// <grl/sumo/ramp_env_traci.hpp> (TraCI).

#include <grl/env/environment.hpp>
#include <grl/graph/observation.hpp>
#include <grl/sumo/backend.hpp>
#include <grl/sumo/config_check.hpp>
#include <grl/sumo/load_errors.hpp>
#include <grl/sumo/metrics.hpp>
#include <grl/sumo/observation_builder.hpp>
#include <grl/sumo/ramp_config.hpp>
#include <grl/sumo/ramp_sizes.hpp>
#include <grl/sumo/reward.hpp>
#include <grl/sumo/scenario_files.hpp>
#include <grl/sumo/session.hpp>
#include <grl/sumo/slot_table.hpp>
#include <grl/sumo/vehicle_tracker.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace grl::sumo {

namespace detail {

// SUMO's LaneChangeAction bits (tools/traci/constants.py); libsumo's headers lack them.
inline constexpr int lca_unknown = 1 << 30;
inline constexpr int lca_blocked = (1 << 9) | (1 << 10) | (1 << 11) | (1 << 12) | (1 << 14) | (1 << 28);

}  // namespace detail

/// SUMO's ramp scenario as a graph environment (satisfies grl::GraphEnvironment).
///
/// Slots: the k-th HV to depart is slot k, the k-th AV slot num_hv + k, for the whole episode.
/// Actions per AV slot: 0 = left (lane + 1), 1 = straight, 2 = right; clamped to the edge's
/// lanes, ignored inside junctions, ignored entirely by the rule-based mode. A back end drives
/// one simulation per process: constructing a second environment on it while one lives throws.
///
/// @tparam Sizes    RampSizes<...>: vehicle counts and lanes (compile time)
/// @tparam Backend  Libsumo (in-process, the default) or Traci (a sumo / sumo-gui process)
template <class Sizes = PaperRampSizes, class Backend = Libsumo>
class RampEnvironment {
  using tracker_type = VehicleTracker<Sizes, Backend>;

 public:
  using sizes_type = Sizes;
  using backend_type = Backend;
  static constexpr int num_hv = Sizes::num_hv;
  static constexpr int num_av = Sizes::num_av;
  static constexpr int num_lanes = Sizes::num_lanes;
  static constexpr int num_nodes = Sizes::num_nodes;
  static constexpr int num_features = Sizes::num_features;
  static constexpr int num_actions = 3;
  static constexpr int num_highway_edges = Sizes::num_highway_edges;
  using observation_type = GraphObservation<num_nodes, num_features, float>;
  using actions_type = ActionVector<num_nodes>;
  using agent_rewards_type = Eigen::Array<double, num_nodes, 1>;
  using slot_table_type = SlotTable<Sizes>;

  /// Validates `config`, generates the scenario files (netconvert only on a cache miss) and
  /// claims the back end's simulation. The simulation starts at the first reset().
  explicit RampEnvironment(RampScenarioConfig config = paper_preset(), SimulatorOptions simulator = {})
      : config_(std::move(config)), session_(simulator) {
    validate(config_);
    files_ = prepare_scenario_files(config_, ScenarioCounts{num_hv, Sizes::num_av_per_ramp, num_lanes});
    // One log per process: runs of the same scenario share its directory.
    const auto dir = files_.sumocfg.parent_path();
    const std::string pid = std::to_string(::getpid());
    errors_log_ = dir / ("sumo-stderr-" + pid + ".log");
    session_.set_gui_log(dir / ("sumo-gui-" + pid + ".log"));
  }

  /// Starts (or reloads) an episode with SUMO seed `seed`, runs the warm-up without actions
  /// and returns the first observation.
  const observation_type& reset(std::uint64_t seed) {
    started_ = false;
    std::vector<std::string> args{"-c", files_.sumocfg.string(), "--seed", std::to_string(sumo_seed(seed)),
                                  "--xml-validation", "never"};
    args.insert(args.end(), config_.sumo_options.begin(), config_.sumo_options.end());
    args.insert(args.end(), episode_options_.begin(), episode_options_.end());
    // libsumo runs in this process: its stderr is ours (sumo-gui's goes to its own log).
    std::optional<StderrCapture> capture;
    if (!session_.options().gui) capture.emplace(errors_log_);
    session_.load(args);
    try {
      tracker_.read_geometry(files_.network.string());
      clear_episode();
      started_ = true;
      for (int i = 0; i < config_.warmup_steps; ++i) {
        Backend::Simulation::step();
        tracker_.observe(config_, metrics_);
      }
    } catch (const std::exception& e) {
      started_ = false;
      throw std::runtime_error(context("reset") + e.what());
    }
    // Some faults (an option value SUMO does not know, a device it cannot build) SUMO only
    // prints and goes on: the load and the warm-up are checked for them.
    if (const std::string errors = capture ? capture->finish() : std::string(); !errors.empty()) {
      started_ = false;
      std::string line = session_.binary();
      for (const auto& a : args) line += " " + a;
      throw std::runtime_error("grl::sumo: SUMO reported errors loading the scenario (" + line + ") or in its " +
                               std::to_string(config_.warmup_steps) + " warm-up steps: " + errors);
    }
    build_observation(tracker_.slots(), config_, obs_);
    terms_ = RewardTerms{};
    agent_rewards_.setZero();
    return obs_;
  }
  /// reset(config().seed).
  const observation_type& reset() { return reset(config_.seed); }

  /// SUMO options for the following reset()s only, after the configuration's sumo_options:
  /// per-episode outputs such as {"--fcd-output", "episode-3/fcd.xml"}. SUMO writes and closes
  /// an episode's outputs when the next episode is loaded or the environment is destroyed.
  void set_episode_options(std::vector<std::string> options) { episode_options_ = std::move(options); }

  /// One agent step: apply_actions, advance_simulation, finish_step.
  StepResult step(const actions_type& actions) {
    apply_actions(actions);
    advance_simulation();
    return finish_step();
  }

  // ---- the three phases of step(), public for tests and the benchmark ------------------

  /// Sends the lane-change commands of `actions` (AV slots with mask 1 on a normal edge).
  /// Throws std::invalid_argument for an action outside {0, 1, 2} in such a slot.
  void apply_actions(const actions_type& actions) {
    require_running("apply_actions");
    if (sumo_steers_avs(config_.mode)) return;
    auto& slots = tracker_.slots();
    for (int i = num_hv; i < num_nodes; ++i) {
      const auto a = actions(i);
      if (slots.present(i) && (a < 0 || a > 2)) {
        throw std::invalid_argument("grl::sumo: action " + std::to_string(a) + " for AV slot " +
                                    std::to_string(i) + "; expected 0 (left), 1 (straight) or 2 (right)");
      }
    }
    int slot = -1;
    commands_ = 0;
    slots.command.fill(CommandStatus::none);
    try {
      for (slot = num_hv; slot < num_nodes; ++slot) {
        const auto s = static_cast<std::size_t>(slot);
        if (!slots.present(slot) || slots.segment[s] < 0) continue;  // never inside a junction
        const int a = actions(slot);
        ++metrics_.actions_requested[a];
        const int lane = slots.lane[s];
        const int target = std::clamp(lane + (a == 0 ? 1 : 0) - (a == 2 ? 1 : 0), 0, num_lanes - 1);
        if (target == lane) {
          slots.command[s] = CommandStatus::kept;
          continue;
        }
        const std::string& id = tracker_.vehicle_id(slot);
        if (config_.mode == ControlMode::rl_safe) {
          const int state = Backend::Vehicle::getLaneChangeState(id, target > lane ? 1 : -1).first;
          if ((state & (detail::lca_unknown | detail::lca_blocked)) != 0) {
            ++metrics_.commands_blocked;
            slots.command[s] = CommandStatus::dropped;
            continue;
          }
        }
        Backend::Vehicle::changeLane(id, target, config_.step_length);
        slots.command[s] = CommandStatus::sent;
        ++commands_;
      }
    } catch (const std::exception& e) {
      over_ = true;
      throw std::runtime_error(context("apply_actions") + "AV slot " + std::to_string(slot) + " ('" +
                               tracker_.vehicle_id(slot) + "'): " + e.what());
    }
  }

  /// The bare simulation step (what BM_SumoStep times).
  void advance_simulation() {
    require_running("advance_simulation");
    try {
      Backend::Simulation::step();
    } catch (const std::exception& e) {
      over_ = true;
      throw std::runtime_error(context("Simulation::step") + e.what());
    }
    advanced_ = true;
  }

  /// Reads the new state, builds the observation and the reward; after advance_simulation().
  StepResult finish_step() {
    if (!advanced_) throw std::logic_error("grl::sumo: finish_step() without advance_simulation() before it");
    advanced_ = false;
    int fresh_collisions = 0;
    try {
      fresh_collisions = tracker_.observe(config_, metrics_);
    } catch (const std::exception& e) {
      over_ = true;
      throw std::runtime_error(context("reading the state") + e.what());
    }
    const auto& slots = tracker_.slots();
    build_observation(slots, config_, obs_);
    terms_ = compute_reward(slots, config_, fresh_collisions);
    compute_agent_rewards(slots, config_, agent_rewards_);
    ++metrics_.steps;
    metrics_.total_reward += terms_.total;
    for (int i = num_hv; i < num_nodes; ++i) {
      if (!slots.present(i)) continue;
      metrics_.av_speed_sum += slots.speed[static_cast<std::size_t>(i)];
      ++metrics_.av_speed_samples;
    }
    StepResult r;
    r.reward = terms_.total;
    r.done = tracker_.all_avs_gone();
    r.truncated = !r.done && metrics_.steps >= config_.horizon;
    over_ = r.done || r.truncated;
    return r;
  }

  // ---- state -------------------------------------------------------------------------
  const observation_type& observation() const { return obs_; }
  /// The last step's reward terms (zero after reset).
  const RewardTerms& reward_terms() const { return terms_; }
  /// The last step's reward split over the AV slots (compute_agent_rewards; zero after reset).
  const agent_rewards_type& agent_rewards() const { return agent_rewards_; }
  const EpisodeMetrics& metrics() const { return metrics_; }
  const StepEvents& last_events() const { return tracker_.events(); }
  /// Lane-change commands the last apply_actions() sent to SUMO.
  int commands_sent() const { return commands_; }
  ControlMode mode() const { return config_.mode; }
  const RampScenarioConfig& config() const { return config_; }
  const ScenarioFiles& files() const { return files_; }
  const slot_table_type& slots() const { return tracker_.slots(); }
  /// The simulator binary the back end runs (sumo or sumo-gui).
  std::string simulator_binary() const { return session_.binary(); }
  /// The simulation time in s (SUMO's clock: warm-up included).
  double simulation_time() const { return Backend::Simulation::getTime(); }
  /// SUMO's ID of the vehicle in `slot` ("" while empty).
  const std::string& vehicle_id(int slot) const { return tracker_.vehicle_id(slot); }
  /// Simulation steps since reset (warm-up included).
  int simulation_step() const { return tracker_.simulation_step(); }
  /// True after done or truncated: step() then throws until reset().
  bool episode_over() const { return over_; }
  /// Distance along the highway at which edge highway_k starts (m).
  double highway_edge_offset(int k) const { return tracker_.highway_edge_offset(k); }
  /// Distance along the highway at which junction highway_j's internal lanes start (m).
  double junction_offset(int j) const { return tracker_.junction_offset(j); }
  /// Length of the through road as SUMO built it (m).
  double road_length() const { return tracker_.road_length(); }

  /// SUMO's --seed is an int: 64-bit seeds are folded deterministically.
  static int sumo_seed(std::uint64_t seed) { return static_cast<int>(seed % 2147483647ull); }

 private:
  void require_running(const char* what) const {
    if (!started_) throw std::logic_error(std::string("grl::sumo: ") + what + "() before reset()");
    if (over_) throw std::logic_error(std::string("grl::sumo: ") + what + "() after the episode ended (done or truncated); call reset()");
  }

  std::string context(const char* what) const {
    std::string c = std::string("grl::sumo: ") + what + " failed at simulation step " +
                    std::to_string(tracker_.simulation_step());
    try {
      if (Backend::Simulation::isLoaded()) c += " (t = " + std::to_string(Backend::Simulation::getTime()) + " s)";
    } catch (...) {  // the simulation may be gone: the step number still locates the error
    }
    return c + ": ";
  }

  void clear_episode() {
    tracker_.clear();
    metrics_ = EpisodeMetrics{};
    terms_ = RewardTerms{};
    over_ = advanced_ = false;
  }

  RampScenarioConfig config_;
  SumoSession<Backend> session_;  // claimed before any file work, released last
  ScenarioFiles files_;
  std::filesystem::path errors_log_;  ///< SUMO's stderr during load and warm-up
  tracker_type tracker_;
  observation_type obs_{};
  RewardTerms terms_{};
  agent_rewards_type agent_rewards_ = agent_rewards_type::Zero();
  EpisodeMetrics metrics_{};
  int commands_ = 0;
  std::vector<std::string> episode_options_;
  bool started_ = false;
  bool over_ = false;
  bool advanced_ = false;
};

}  // namespace grl::sumo
