#pragma once
// The libsumo adapter: SUMO's two-off-ramp highway as a GraphEnvironment (docs/architecture.md).
// Each step: AV lane-change actions -> Simulation::step -> departures/arrivals -> per-slot
// state from libsumo's getters -> graph tensors and the four reward terms.

#include <grl/env/environment.hpp>
#include <grl/graph/observation.hpp>
#include <grl/sumo/config_check.hpp>
#include <grl/sumo/metrics.hpp>
#include <grl/sumo/observation_builder.hpp>
#include <grl/sumo/ramp_config.hpp>
#include <grl/sumo/ramp_sizes.hpp>
#include <grl/sumo/reward.hpp>
#include <grl/sumo/road_names.hpp>
#include <grl/sumo/scenario_files.hpp>
#include <grl/sumo/session.hpp>
#include <grl/sumo/slot_table.hpp>

#include <libsumo/Edge.h>
#include <libsumo/Lane.h>
#include <libsumo/Simulation.h>
#include <libsumo/Vehicle.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace grl::sumo {

namespace detail {

// SUMO's LaneChangeAction bits (tools/traci/constants.py); libsumo's headers lack them.
inline constexpr int lca_unknown = 1 << 30;
inline constexpr int lca_blocked = (1 << 9) | (1 << 10) | (1 << 11) | (1 << 12) | (1 << 14) | (1 << 28);
/// Lane-change mode under RL: only TraCI requests move the AV, respecting safe gaps.
inline constexpr int lane_change_mode_rl = 512;

}  // namespace detail

/// SUMO's ramp scenario as a graph environment (satisfies grl::GraphEnvironment).
///
/// Slots: the k-th HV to depart is slot k, the k-th AV slot num_hv + k, for the whole episode.
/// Actions per AV slot: 0 = left (lane + 1), 1 = straight, 2 = right; clamped to the edge's
/// lanes, ignored inside junctions, ignored entirely by the rule-based mode. libsumo allows
/// one simulation per process: constructing a second RampEnvironment while one lives throws.
///
/// @tparam Sizes  RampSizes<...>: vehicle counts and lanes (compile time)
template <class Sizes = PaperRampSizes>
class RampEnvironment {
 public:
  using sizes_type = Sizes;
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
  /// claims the process's libsumo simulation. The simulation starts at the first reset().
  explicit RampEnvironment(RampScenarioConfig config = paper_preset()) : config_(std::move(config)) {
    validate(config_);
    files_ = prepare_scenario_files(config_, ScenarioCounts{num_hv, Sizes::num_av_per_ramp, num_lanes});
    for (auto& id : ids_) id.reserve(32);  // departures then assign without allocating
    for (int r = 0; r < Sizes::num_ramps; ++r) {
      exit_routes_[static_cast<std::size_t>(r)] = {edge_name("highway_", r), edge_name("off_ramp_", r)};
    }
    for (int k = 0; k < num_highway_edges; ++k) {
      for (int e = k; e < num_highway_edges; ++e) through_routes_[static_cast<std::size_t>(k)].push_back(edge_name("highway_", e));
    }
  }

  /// Starts (or reloads) an episode with SUMO seed `seed`, runs the warm-up without actions
  /// and returns the first observation.
  const observation_type& reset(std::uint64_t seed) {
    started_ = false;
    std::vector<std::string> args{"-c", files_.sumocfg.string(), "--seed", std::to_string(sumo_seed(seed)),
                                  "--xml-validation", "never"};
    args.insert(args.end(), config_.sumo_options.begin(), config_.sumo_options.end());
    args.insert(args.end(), episode_options_.begin(), episode_options_.end());
    session_.load(args);
    try {
      if (!geometry_ready_) read_geometry();
      clear_episode();
      started_ = true;
      for (int i = 0; i < config_.warmup_steps; ++i) {
        libsumo::Simulation::step();
        observe();
      }
    } catch (const std::exception& e) {
      started_ = false;
      throw std::runtime_error(context("reset") + e.what());
    }
    build_observation(slots_, config_, obs_);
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
    for (int i = num_hv; i < num_nodes; ++i) {
      const auto a = actions(i);
      if (slots_.present(i) && (a < 0 || a > 2)) {
        throw std::invalid_argument("grl::sumo: action " + std::to_string(a) + " for AV slot " +
                                    std::to_string(i) + "; expected 0 (left), 1 (straight) or 2 (right)");
      }
    }
    int slot = -1;
    commands_ = 0;
    slots_.command.fill(CommandStatus::none);
    try {
      for (slot = num_hv; slot < num_nodes; ++slot) {
        const auto s = static_cast<std::size_t>(slot);
        if (!slots_.present(slot) || slots_.segment[s] < 0) continue;  // never inside a junction
        const int a = actions(slot);
        ++metrics_.actions_requested[a];
        const int lane = slots_.lane[s];
        const int target = std::clamp(lane + (a == 0 ? 1 : 0) - (a == 2 ? 1 : 0), 0, num_lanes - 1);
        if (target == lane) continue;
        if (config_.mode == ControlMode::rl_safe) {
          const int state = libsumo::Vehicle::getLaneChangeState(ids_[s], target > lane ? 1 : -1).first;
          if ((state & (detail::lca_unknown | detail::lca_blocked)) != 0) {
            ++metrics_.commands_blocked;
            slots_.command[s] = CommandStatus::dropped;
            continue;
          }
        }
        libsumo::Vehicle::changeLane(ids_[s], target, config_.step_length);
        slots_.command[s] = CommandStatus::sent;
        ++commands_;
      }
    } catch (const std::exception& e) {
      over_ = true;
      throw std::runtime_error(context("apply_actions") + "AV slot " + std::to_string(slot) + " ('" +
                               ids_[static_cast<std::size_t>(slot)] + "'): " + e.what());
    }
  }

  /// The bare libsumo step (what BM_SumoStep times).
  void advance_simulation() {
    require_running("advance_simulation");
    try {
      libsumo::Simulation::step();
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
      fresh_collisions = observe();
    } catch (const std::exception& e) {
      over_ = true;
      throw std::runtime_error(context("reading the state") + e.what());
    }
    build_observation(slots_, config_, obs_);
    terms_ = compute_reward(slots_, config_, fresh_collisions);
    compute_agent_rewards(slots_, config_, agent_rewards_);
    ++metrics_.steps;
    metrics_.total_reward += terms_.total;
    for (int i = num_hv; i < num_nodes; ++i) {
      if (!slots_.present(i)) continue;
      metrics_.av_speed_sum += slots_.speed[static_cast<std::size_t>(i)];
      ++metrics_.av_speed_samples;
    }
    StepResult r;
    r.reward = terms_.total;
    r.done = all_avs_gone();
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
  const StepEvents& last_events() const { return events_; }
  /// Lane-change commands the last apply_actions() sent to libsumo.
  int commands_sent() const { return commands_; }
  ControlMode mode() const { return config_.mode; }
  const RampScenarioConfig& config() const { return config_; }
  const ScenarioFiles& files() const { return files_; }
  const slot_table_type& slots() const { return slots_; }
  /// The simulation time in s (SUMO's clock: warm-up included).
  double simulation_time() const { return libsumo::Simulation::getTime(); }
  /// libsumo's ID of the vehicle in `slot` ("" while empty).
  const std::string& vehicle_id(int slot) const { return ids_.at(static_cast<std::size_t>(slot)); }
  /// Simulation steps since reset (warm-up included).
  int simulation_step() const { return sim_step_; }
  /// True after done or truncated: step() then throws until reset().
  bool episode_over() const { return over_; }
  /// Distance along the highway at which edge highway_k starts (m).
  double highway_edge_offset(int k) const { return hw_offset_.at(static_cast<std::size_t>(k)); }
  /// Distance along the highway at which junction highway_j's internal lanes start (m).
  double junction_offset(int j) const { return junction_offset_.at(static_cast<std::size_t>(j)); }
  /// Length of the through road as SUMO built it (m).
  double road_length() const { return road_length_; }

  /// SUMO's --seed is an int: 64-bit seeds are folded deterministically.
  static int sumo_seed(std::uint64_t seed) { return static_cast<int>(seed % 2147483647ull); }

 private:
  static std::string edge_name(const char* prefix, int k) { return prefix + std::to_string(k); }

  void require_running(const char* what) const {
    if (!started_) throw std::logic_error(std::string("grl::sumo: ") + what + "() before reset()");
    if (over_) throw std::logic_error(std::string("grl::sumo: ") + what + "() after the episode ended (done or truncated); call reset()");
  }

  std::string context(const char* what) const {
    std::string c = std::string("grl::sumo: ") + what + " failed at simulation step " + std::to_string(sim_step_);
    try {
      if (libsumo::Simulation::isLoaded()) c += " (t = " + std::to_string(libsumo::Simulation::getTime()) + " s)";
    } catch (...) {  // the simulation may be gone: the step number still locates the error
    }
    return c + ": ";
  }

  void read_geometry() {
    for (int k = 0; k < num_highway_edges; ++k) {
      const int lanes = libsumo::Edge::getLaneNumber(edge_name("highway_", k));
      if (lanes != num_lanes) {
        throw std::runtime_error("network edge highway_" + std::to_string(k) + " has " + std::to_string(lanes) +
                                 " lanes; expected " + std::to_string(num_lanes) + " (" + files_.network.string() + ")");
      }
    }
    hw_offset_[0] = 0.0;
    junction_offset_[0] = 0.0;
    for (int k = 0; k + 1 < num_highway_edges; ++k) {
      const auto s = static_cast<std::size_t>(k);
      const std::string lane = edge_name("highway_", k) + "_0";
      const std::string next = edge_name("highway_", k + 1) + "_0";
      junction_offset_[s + 1] = hw_offset_[s] + libsumo::Lane::getLength(lane);
      double internal = 0.0;
      for (const auto& link : libsumo::Lane::getLinks(lane)) {
        if (link.approachedLane == next && !link.approachedInternal.empty()) {
          internal = libsumo::Lane::getLength(link.approachedInternal);
        }
      }
      hw_offset_[s + 1] = junction_offset_[s + 1] + internal;
    }
    road_length_ = hw_offset_[num_highway_edges - 1] + libsumo::Lane::getLength(edge_name("highway_", num_highway_edges - 1) + "_0");
    geometry_ready_ = true;
  }

  void clear_episode() {
    slots_.clear();
    for (auto& id : ids_) id.clear();
    have_lane_.fill(false);
    route_exit_.fill(false);
    colliding_.fill(false);
    last_change_.fill(INT_MIN / 2);
    any_colliding_ = false;
    hv_count_ = av_count_ = 0;
    metrics_ = EpisodeMetrics{};
    events_ = StepEvents{};
    terms_ = RewardTerms{};
    sim_step_ = 0;
    over_ = advanced_ = false;
  }

  bool all_avs_gone() const {
    if (av_count_ < num_av) return false;
    for (int i = num_hv; i < num_nodes; ++i) {
      if (slots_.present(i)) return false;
    }
    return true;
  }

  int find_slot(const std::string& id) const {
    for (int i = 0; i < num_nodes; ++i) {
      if (ids_[static_cast<std::size_t>(i)] == id) return i;
    }
    return -1;
  }

  /// Updates the slot table after a simulation step; returns the vehicles newly in collision.
  int observe() {
    events_ = StepEvents{};
    ++sim_step_;
    slots_.lane_change_penalised.fill(false);
    slots_.collided.fill(false);
    slots_.exit_event.fill(0);
    // Arrivals first: an arrived vehicle can no longer be queried. The *Number getters avoid
    // building ID lists on the (most) steps without events.
    events_.arrived = libsumo::Simulation::getArrivedNumber();
    if (events_.arrived > 0) {
      for (const auto& id : libsumo::Simulation::getArrivedIDList()) {
        const int s = find_slot(id);
        if (s < 0 || !slots_.present(s)) continue;  // e.g. the end of an off-ramp
        slots_.status[static_cast<std::size_t>(s)] = SlotStatus::left;
        if (slot_table_type::is_av(s)) {
          ++metrics_.highway_end_exits;
          slots_.exit_event[static_cast<std::size_t>(s)] = -1;
        }
      }
    }
    if (libsumo::Simulation::getDepartedNumber() > 0) {
      for (const auto& id : libsumo::Simulation::getDepartedIDList()) admit(id);
    }
    for (int s = 0; s < num_nodes; ++s) {
      if (slots_.present(s)) query(s);
    }
    if (config_.mode != ControlMode::rule_based) route();
    return update_collisions();
  }

  void admit(const std::string& id) {
    const std::string_view v = id;
    const bool hv = v.substr(0, 3) == "hv.";
    const int ramp = v.substr(0, 5) == "av_0." ? 0 : v.substr(0, 5) == "av_1." ? 1 : -1;
    if (!hv && ramp < 0) {
      throw std::runtime_error("vehicle '" + id + "' departed; expected only the flows hv, av_0 and av_1");
    }
    const int slot = hv ? hv_count_ : num_hv + av_count_;
    if ((hv && hv_count_ >= num_hv) || (!hv && av_count_ >= num_av)) {
      throw std::runtime_error("vehicle '" + id + "' departed but all " + std::to_string(hv ? num_hv : num_av) +
                               (hv ? " HV" : " AV") + " slots are taken");
    }
    (hv ? hv_count_ : av_count_)++;
    (hv ? metrics_.departed_hv : metrics_.departed_av)++;
    const auto s = static_cast<std::size_t>(slot);
    ids_[s] = id;
    slots_.status[s] = SlotStatus::on_highway;
    slots_.ramp[s] = static_cast<std::int8_t>(ramp);
    const int mode = hv ? config_.hv_lane_change_mode
                        : sumo_steers_avs(config_.mode) ? config_.av_rule_lane_change_mode
                                                                  : detail::lane_change_mode_rl;
    libsumo::Vehicle::setLaneChangeMode(id, mode);
    ++events_.departed;
  }

  void query(int slot) {
    const auto s = static_cast<std::size_t>(slot);
    const std::string& id = ids_[s];
    const std::string lane_id = libsumo::Vehicle::getLaneID(id);  // short IDs: no heap (SSO)
    int lane = -1;
    const detail::Road r = detail::classify_lane(lane_id, &lane);
    if (r.kind == detail::Road::off_ramp && r.index < Sizes::num_ramps) {
      slots_.status[s] = SlotStatus::left;
      ++events_.exited;
      if (slot_table_type::is_av(slot)) {
        const bool own = r.index == slots_.ramp[s];
        (own ? metrics_.own_ramp_exits : metrics_.wrong_ramp_exits)++;
        slots_.exit_event[s] = own ? 1 : -1;
      }
      return;
    }
    const bool on_edge = r.kind == detail::Road::highway && r.index < num_highway_edges;
    const bool in_junction = r.kind == detail::Road::junction && r.index >= 1 && r.index < num_highway_edges;
    if (!on_edge && !in_junction) {
      throw std::runtime_error("vehicle '" + id + "' is on lane '" + lane_id + "', which is not part of the ramp scenario");
    }
    const auto k = static_cast<std::size_t>(r.index);
    if (on_edge) {
      if (lane >= num_lanes) {
        throw std::runtime_error("vehicle '" + id + "' is on lane '" + lane_id + "'; the highway has " +
                                 std::to_string(num_lanes) + " lanes");
      }
      slots_.x[s] = hw_offset_[k] + libsumo::Vehicle::getLanePosition(id);
      slots_.segment[s] = static_cast<std::int8_t>(r.index);
      if (have_lane_[s] && lane != slots_.lane[s]) {
        slots_.lane_change_penalised[s] = sim_step_ - last_change_[s] < config_.lane_change_window;
        last_change_[s] = sim_step_;
      }
      slots_.lane[s] = static_cast<std::int8_t>(lane);
      have_lane_[s] = true;
    } else {  // inside the junction: keep the lane of the edge before it
      slots_.x[s] = junction_offset_[k] + libsumo::Vehicle::getLanePosition(id);
      slots_.segment[s] = -1;
    }
    slots_.speed[s] = libsumo::Vehicle::getSpeed(id);
  }

  /// The reference's router: an AV in lane 0 of the edge before its ramp is sent to the ramp;
  /// anywhere else on a highway edge it follows the through route. Routes are set only when
  /// the wanted one differs from the current one.
  void route() {
    for (int slot = num_hv; slot < num_nodes; ++slot) {
      const auto s = static_cast<std::size_t>(slot);
      if (!slots_.present(slot) || slots_.segment[s] < 0) continue;
      const bool want_exit = slots_.segment[s] == slots_.ramp[s] && slots_.lane[s] == 0;
      if (want_exit == route_exit_[s]) continue;
      libsumo::Vehicle::setRoute(ids_[s], want_exit ? exit_routes_[static_cast<std::size_t>(slots_.ramp[s])]
                                                   : through_routes_[static_cast<std::size_t>(slots_.segment[s])]);
      route_exit_[s] = want_exit;
      ++events_.rerouted;
    }
  }

  int update_collisions() {
    const int n = libsumo::Simulation::getCollidingVehiclesNumber();
    events_.colliding = n;
    if (n == 0) {
      if (any_colliding_) colliding_.fill(false);
      any_colliding_ = false;
      return 0;
    }
    std::array<bool, num_nodes> now{};
    for (const auto& id : libsumo::Simulation::getCollidingVehiclesIDList()) {
      const int s = find_slot(id);
      if (s >= 0) now[static_cast<std::size_t>(s)] = true;
    }
    int fresh = 0;
    for (std::size_t s = 0; s < now.size(); ++s) {
      slots_.collided[s] = now[s] && !colliding_[s];
      fresh += slots_.collided[s] ? 1 : 0;
    }
    colliding_ = now;
    any_colliding_ = true;
    metrics_.collisions += fresh;
    return fresh;
  }

  RampScenarioConfig config_;
  SumoSession session_;  // claimed before any file work, released last
  ScenarioFiles files_;
  std::array<std::string, num_nodes> ids_{};
  slot_table_type slots_{};
  std::array<bool, num_nodes> have_lane_{};
  std::array<bool, num_nodes> route_exit_{};
  std::array<bool, num_nodes> colliding_{};
  std::array<int, num_nodes> last_change_{};
  std::array<std::vector<std::string>, Sizes::num_ramps> exit_routes_{};
  std::array<std::vector<std::string>, num_highway_edges> through_routes_{};
  std::array<double, num_highway_edges> hw_offset_{};
  std::array<double, num_highway_edges> junction_offset_{};
  double road_length_ = 0.0;
  observation_type obs_{};
  RewardTerms terms_{};
  agent_rewards_type agent_rewards_ = agent_rewards_type::Zero();
  EpisodeMetrics metrics_{};
  StepEvents events_{};
  int hv_count_ = 0;
  int av_count_ = 0;
  int sim_step_ = 0;
  int commands_ = 0;
  std::vector<std::string> episode_options_;
  bool any_colliding_ = false;
  bool geometry_ready_ = false;
  bool started_ = false;
  bool over_ = false;
  bool advanced_ = false;
};

/// The paper's scenario: 20 HVs, 20 AVs, 3 lanes, F = 8.
using PaperRampEnvironment = RampEnvironment<PaperRampSizes>;
static_assert(GraphEnvironment<PaperRampEnvironment>, "RampEnvironment must satisfy grl::GraphEnvironment");

}  // namespace grl::sumo
