#pragma once
// The paper's two-off-ramp highway as a Scenario (grl/sumo/scenario.hpp): its names, sizes,
// configuration and files, and the model that drives it on a back end. RampEnvironment
// (environment.hpp) is ScenarioEnvironment over it with the ramp's geometry accessors.

#include <grl/graph/observation.hpp>
#include <grl/sumo/backend.hpp>
#include <grl/sumo/lane_change.hpp>
#include <grl/sumo/ramp/config.hpp>
#include <grl/sumo/ramp/files.hpp>
#include <grl/sumo/ramp/metrics.hpp>
#include <grl/sumo/ramp/observation.hpp>
#include <grl/sumo/ramp/reward.hpp>
#include <grl/sumo/ramp/sizes.hpp>
#include <grl/sumo/ramp/slot_table.hpp>
#include <grl/sumo/ramp/tracker.hpp>
#include <grl/sumo/ramp/validate.hpp>
#include <grl/sumo/scenario.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace grl::sumo {

namespace detail {
inline constexpr std::array<std::string_view, 8> ramp_lane_names{"lane_0", "lane_1", "lane_2", "lane_3",
                                                                  "lane_4", "lane_5", "lane_6", "lane_7"};
inline constexpr std::array<std::string_view, 3> ramp_intention_names{"intention_through", "intention_ramp_0",
                                                                      "intention_ramp_1"};

template <class Sizes>
constexpr auto ramp_feature_names() {
  static_assert(Sizes::num_lanes <= static_cast<int>(ramp_lane_names.size()), "ramp feature names: at most 8 lanes");
  std::array<std::string_view, Sizes::num_features> n{};
  n[0] = "speed";  // v / vmax of the vehicle's class
  n[1] = "x";      // X / highway_length
  for (int l = 0; l < Sizes::num_lanes; ++l) n[static_cast<std::size_t>(2 + l)] = ramp_lane_names[static_cast<std::size_t>(l)];
  for (int k = 0; k < Sizes::num_intentions; ++k)
    n[static_cast<std::size_t>(2 + Sizes::num_lanes + k)] = ramp_intention_names[static_cast<std::size_t>(k)];
  return n;
}
}  // namespace detail

/// The ramp scenario's model on `Backend`: the vehicle tracker (slots, geometry, routing,
/// collisions) plus the lane-change commands, the tensors and the reward.
///
/// Actions per AV slot: 0 = left (lane + 1), 1 = straight, 2 = right; clamped to the edge's
/// lanes, ignored inside junctions, ignored entirely by the rule-based modes; a change that
/// would come within min_lane_change_interval of the AV's previous one is held back.
template <class Sizes, SumoBackend Backend>
class RampModel : public VehicleTracker<Sizes, Backend> {
  using tracker = VehicleTracker<Sizes, Backend>;

 public:
  static constexpr int num_hv = Sizes::num_hv;
  static constexpr int num_nodes = Sizes::num_nodes;
  static constexpr int num_lanes = Sizes::num_lanes;

  void read_geometry(const ScenarioFiles& files) { tracker::read_geometry(files.network.string()); }

  void apply_actions(const RampScenarioConfig& config, const ActionVector<num_nodes>& actions, EpisodeMetrics& metrics) {
    if (sumo_steers_avs(config.mode)) return;
    auto& slots = this->slots();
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
        ++metrics.actions_requested[a];
        const int lane = slots.lane[s];
        const int target = std::clamp(lane + (a == 0 ? 1 : 0) - (a == 2 ? 1 : 0), 0, num_lanes - 1);
        if (target == lane) {
          slots.command[s] = CommandStatus::kept;
          continue;
        }
        // The change would come in the next step, steps_since + 1 after the previous one.
        if ((this->steps_since_lane_change(slot) + 1) * config.step_length < config.min_lane_change_interval) {
          slots.command[s] = CommandStatus::held;
          continue;
        }
        const std::string& id = this->vehicle_id(slot);
        if (config.mode == ControlMode::rl_safe && detail::lane_change_blocked<Backend>(id, target > lane ? 1 : -1)) {
          ++metrics.commands_blocked;
          slots.command[s] = CommandStatus::dropped;
          continue;
        }
        Backend::Vehicle::changeLane(id, target, config.step_length);
        slots.command[s] = CommandStatus::sent;
        ++commands_;
      }
    } catch (const std::exception& e) {
      throw std::runtime_error("AV slot " + std::to_string(slot) + " ('" + this->vehicle_id(slot) + "'): " + e.what());
    }
  }

  template <int N, int F>
  void build_observation(const RampScenarioConfig& config, GraphObservation<N, F, float>& obs) const {
    sumo::build_observation(this->slots(), config, obs);
  }
  RewardTerms reward(const RampScenarioConfig& config, int fresh_collisions) const {
    return compute_reward(this->slots(), config, fresh_collisions);
  }
  void agent_rewards(const RampScenarioConfig& config, Eigen::Array<double, num_nodes, 1>& out) const {
    compute_agent_rewards(this->slots(), config, out);
  }
  void count_agent_step(const RampScenarioConfig& config, EpisodeMetrics& m) const {
    const auto& slots = this->slots();
    for (int i = 0; i < num_nodes; ++i) {
      if (!slots.present(i)) continue;
      const auto si = static_cast<std::size_t>(i);
      m.speed_sum += slots.speed[si];
      ++m.speed_samples;
      if (i < num_hv) continue;
      m.av_speed_sum += slots.speed[si];
      ++m.av_speed_samples;
      m.av_distance_m += slots.speed[si] * config.step_length;
      m.av_lane_changes += slots.lane_changed[si] ? 1 : 0;
      m.lane_change_reversals += slots.lane_change_reversed[si] ? 1 : 0;
    }
  }
  bool done() const { return this->all_avs_gone(); }
  /// Lane-change commands the last apply_actions() sent to SUMO.
  int commands_sent() const { return commands_; }

 private:
  int commands_ = 0;
};

/// The ramp scenario with compile-time sizes `Sizes` (RampSizes<...>).
template <class Sizes = PaperRampSizes>
struct RampScenario {
  using sizes_type = Sizes;
  using config_type = RampScenarioConfig;
  using metrics_type = EpisodeMetrics;
  using reward_terms_type = RewardTerms;
  using slot_table_type = SlotTable<Sizes>;
  template <class Backend>
  using model = RampModel<Sizes, Backend>;

  static constexpr std::string_view name = "ramp";
  static constexpr int num_nodes = Sizes::num_nodes;
  static constexpr int num_features = Sizes::num_features;
  static constexpr int num_actions = 3;
  static constexpr std::array<std::string_view, num_features> feature_names = detail::ramp_feature_names<Sizes>();
  static constexpr std::array<std::string_view, num_actions> action_names{"left", "straight", "right"};
  static constexpr int no_op_action = 1;  // straight: no lane change

  static ScenarioFiles prepare_files(const RampScenarioConfig& config) {
    return prepare_scenario_files(config, ScenarioCounts{Sizes::num_hv, Sizes::num_av_per_ramp, Sizes::num_lanes});
  }
};

/// The ramp's reward terms by name, as the logs write them (reward = Σ weight × term).
template <class Visitor>
constexpr void for_each_term(const RewardTerms& t, Visitor&& v) {
  v("reward_intention", t.intention);
  v("reward_speed", t.average_speed);
  v("penalty_lane_change", t.lane_change);
  v("penalty_collision", t.collision);
}

}  // namespace grl::sumo
