#pragma once
// One environment template for every SUMO scenario (scenario.hpp): any Scenario as a
// grl::GraphEnvironment on a back end. Each step: the scenario's model sends the AVs'
// commands -> Simulation::step -> the model reads the new state -> graph tensors and reward
// terms. This header includes no SUMO header: include a back end (libsumo_backend.hpp or
// traci_backend.hpp) in the unit that names the environment.

#include <grl/env/environment.hpp>
#include <grl/graph/observation.hpp>
#include <grl/sumo/backend.hpp>
#include <grl/sumo/load_errors.hpp>
#include <grl/sumo/scenario.hpp>
#include <grl/sumo/seed.hpp>
#include <grl/sumo/session.hpp>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace grl::sumo {

/// Scenario `S` as a graph environment (satisfies grl::GraphEnvironment). A back end drives
/// one simulation per process: constructing a second environment on it while one lives throws.
///
/// @tparam S        a Scenario (scenario.hpp): sizes, configuration, files, model
/// @tparam Backend  Libsumo (in-process, the default) or Traci (a sumo / sumo-gui process)
template <Scenario S, class Backend = Libsumo>
class ScenarioEnvironment {
 public:
  using scenario_type = S;
  using backend_type = Backend;
  using config_type = typename S::config_type;
  using metrics_type = typename S::metrics_type;
  using reward_terms_type = typename S::reward_terms_type;
  using slot_table_type = typename S::slot_table_type;
  using model_type = typename S::template model<Backend>;
  static constexpr int num_nodes = S::num_nodes;
  static constexpr int num_features = S::num_features;
  static constexpr int num_actions = S::num_actions;
  using observation_type = GraphObservation<num_nodes, num_features, float>;
  using actions_type = ActionVector<num_nodes>;
  using agent_rewards_type = Eigen::Array<double, num_nodes, 1>;
  static_assert(ScenarioModel<model_type, S>, "S::model<Backend> lacks a member ScenarioEnvironment calls (scenario.hpp)");

  /// Validates `config`, generates the scenario files (netconvert only on a cache miss) and
  /// claims the back end's simulation. The simulation starts at the first reset().
  explicit ScenarioEnvironment(config_type config, SimulatorOptions simulator = {})
      : config_(std::move(config)), session_(simulator) {
    validate(config_);
    files_ = S::prepare_files(config_);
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
      model_.read_geometry(files_);
      clear_episode();
      started_ = true;
      for (int i = 0; i < config_.warmup_steps; ++i) {
        Backend::Simulation::step();
        model_.observe(config_, metrics_);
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
    model_.build_observation(config_, obs_);
    terms_ = reward_terms_type{};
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

  /// Sends the AVs' commands of `actions` (the scenario's model says which slots can act).
  /// Throws std::invalid_argument for an action outside the scenario's in such a slot.
  void apply_actions(const actions_type& actions) {
    require_running("apply_actions");
    try {
      model_.apply_actions(config_, actions, metrics_);
    } catch (const std::invalid_argument&) {
      throw;  // the caller's bad action: the episode goes on
    } catch (const std::exception& e) {
      over_ = true;
      throw std::runtime_error(context("apply_actions") + e.what());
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
      fresh_collisions = model_.observe(config_, metrics_);
    } catch (const std::exception& e) {
      over_ = true;
      throw std::runtime_error(context("reading the state") + e.what());
    }
    model_.build_observation(config_, obs_);
    terms_ = model_.reward(config_, fresh_collisions);
    model_.agent_rewards(config_, agent_rewards_);
    ++metrics_.steps;
    metrics_.total_reward += terms_.total;
    model_.count_agent_step(config_, metrics_);
    StepResult r;
    r.reward = terms_.total;
    r.done = model_.done();
    r.truncated = !r.done && metrics_.steps >= config_.horizon;
    over_ = r.done || r.truncated;
    return r;
  }

  // ---- state -------------------------------------------------------------------------
  const observation_type& observation() const { return obs_; }
  /// The last step's reward terms (zero after reset).
  const reward_terms_type& reward_terms() const { return terms_; }
  /// The last step's reward split over the AV slots (zero after reset).
  const agent_rewards_type& agent_rewards() const { return agent_rewards_; }
  const metrics_type& metrics() const { return metrics_; }
  const StepEvents& last_events() const { return model_.events(); }
  ControlMode mode() const { return config_.mode; }
  const config_type& config() const { return config_; }
  const ScenarioFiles& files() const { return files_; }
  const slot_table_type& slots() const { return model_.slots(); }
  /// The scenario's model: its geometry and per-slot state beyond the slot table.
  const model_type& model() const { return model_; }
  /// The simulator binary the back end runs (sumo or sumo-gui).
  std::string simulator_binary() const { return session_.binary(); }
  /// The simulation time in s (SUMO's clock: warm-up included).
  double simulation_time() const { return Backend::Simulation::getTime(); }
  /// SUMO's ID of the vehicle in `slot` ("" while empty).
  const std::string& vehicle_id(int slot) const { return model_.vehicle_id(slot); }
  /// Simulation steps since reset (warm-up included).
  int simulation_step() const { return model_.simulation_step(); }
  /// True after done or truncated: step() then throws until reset().
  bool episode_over() const { return over_; }

 private:
  void require_running(const char* what) const {
    if (!started_) throw std::logic_error(std::string("grl::sumo: ") + what + "() before reset()");
    if (over_) throw std::logic_error(std::string("grl::sumo: ") + what + "() after the episode ended (done or truncated); call reset()");
  }

  std::string context(const char* what) const {
    std::string c = std::string("grl::sumo: ") + what + " failed at simulation step " +
                    std::to_string(model_.simulation_step());
    try {
      if (Backend::Simulation::isLoaded()) c += " (t = " + std::to_string(Backend::Simulation::getTime()) + " s)";
    } catch (...) {  // the simulation may be gone: the step number still locates the error
    }
    return c + ": ";
  }

  void clear_episode() {
    model_.clear();
    metrics_ = metrics_type{};
    terms_ = reward_terms_type{};
    over_ = advanced_ = false;
  }

  config_type config_;
  SumoSession<Backend> session_;  // claimed before any file work, released last
  ScenarioFiles files_;
  std::filesystem::path errors_log_;  ///< SUMO's stderr during load and warm-up
  model_type model_;
  observation_type obs_{};
  reward_terms_type terms_{};
  agent_rewards_type agent_rewards_ = agent_rewards_type::Zero();
  metrics_type metrics_{};
  std::vector<std::string> episode_options_;
  bool started_ = false;
  bool over_ = false;
  bool advanced_ = false;
};

}  // namespace grl::sumo
