#pragma once
// The on-ramp merge as a Scenario (grl/sumo/scenario.hpp): its names, sizes, configuration and
// files, and the model that drives it on a back end. MergeEnvironment (environment.hpp) is
// ScenarioEnvironment over it with the merge's geometry accessors.

#include <grl/graph/observation.hpp>
#include <grl/sumo/backend.hpp>
#include <grl/sumo/lane_change.hpp>
#include <grl/sumo/merge/config.hpp>
#include <grl/sumo/merge/files.hpp>
#include <grl/sumo/merge/metrics.hpp>
#include <grl/sumo/merge/observation.hpp>
#include <grl/sumo/merge/reward.hpp>
#include <grl/sumo/merge/sizes.hpp>
#include <grl/sumo/merge/slot_table.hpp>
#include <grl/sumo/merge/tracker.hpp>
#include <grl/sumo/merge/validate.hpp>
#include <grl/sumo/scenario.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace grl::sumo {

/// The merge's actions per AV slot.
enum MergeAction : int { merge_keep = 0, merge_left = 1, merge_right = 2, merge_faster = 3, merge_slower = 4 };

namespace detail {
inline constexpr std::array<std::string_view, 8> merge_main_lane_names{"lane_0", "lane_1", "lane_2", "lane_3",
                                                                        "lane_4", "lane_5", "lane_6", "lane_7"};

template <class Sizes>
constexpr auto merge_feature_names() {
  std::array<std::string_view, Sizes::num_features> n{};
  std::size_t k = 0;
  n[k++] = "speed";     // v / main_speed_limit
  n[k++] = "x";         // X / road length
  n[k++] = "lane_acc";  // on the ramp or the acceleration lane
  for (int l = 0; l < Sizes::num_main_lanes; ++l) n[k++] = merge_main_lane_names[static_cast<std::size_t>(l)];
  n[k++] = "from_ramp";
  n[k++] = "to_merge_end";  // (acceleration lane's end − X) / its length, on the ramp or that lane
  n[k++] = "is_av";
  return n;
}
}  // namespace detail

/// The merge's model on `Backend`: the vehicle tracker (slots, geometry, merges, collisions)
/// plus the AVs' commands, the tensors and the reward.
///
/// Actions per AV slot on a normal edge (none inside a junction, none when SUMO steers the
/// AVs): 0 keep, 1 left (lane + 1), 2 right (lane − 1), both clamped to the edge's lanes;
/// 3 faster, 4 slower: a target speed of the current one ± speed_step in [0, main limit],
/// held by SUMO (speed mode 31: the safe speed still caps it) until the next faster/slower.
template <class Sizes, SumoBackend Backend>
class MergeModel : public MergeTracker<Sizes, Backend> {
  using tracker = MergeTracker<Sizes, Backend>;

 public:
  static constexpr int num_nodes = Sizes::num_nodes;

  void read_geometry(const ScenarioFiles& files) { tracker::read_geometry(files.network.string()); }

  void apply_actions(const MergeScenarioConfig& config, const ActionVector<num_nodes>& actions, MergeMetrics& metrics) {
    commands_ = 0;
    if (sumo_steers_avs(config.mode)) return;
    auto& slots = this->slots();
    for (int i = 0; i < num_nodes; ++i) {
      const auto a = actions(i);
      if (slots.present_av(i) && (a < merge_keep || a > merge_slower)) {
        throw std::invalid_argument("grl::sumo: action " + std::to_string(a) + " for AV slot " + std::to_string(i) +
                                    "; expected 0 (keep), 1 (left), 2 (right), 3 (faster) or 4 (slower)");
      }
    }
    slots.command.fill(CommandStatus::none);
    int slot = -1;
    try {
      for (slot = 0; slot < num_nodes; ++slot) {
        const auto s = static_cast<std::size_t>(slot);
        if (!slots.present_av(slot) || slots.edge_lanes[s] == 0) continue;  // never inside a junction
        const int a = actions(slot);
        ++metrics.actions_requested[a];
        slots.command[s] = command(slot, a, config, metrics);
        commands_ += slots.command[s] == CommandStatus::sent ? 1 : 0;
      }
    } catch (const std::exception& e) {
      throw std::runtime_error("AV slot " + std::to_string(slot) + " ('" + this->vehicle_id(slot) + "'): " + e.what());
    }
  }

  template <int N, int F>
  void build_observation(const MergeScenarioConfig& config, GraphObservation<N, F, float>& obs) const {
    build_merge_observation(this->slots(), this->geometry(), config, obs);
  }
  MergeRewardTerms reward(const MergeScenarioConfig& config, int fresh_collisions) const {
    return compute_merge_reward(this->slots(), this->geometry(), config, fresh_collisions);
  }
  void agent_rewards(const MergeScenarioConfig& config, Eigen::Array<double, num_nodes, 1>& out) const {
    compute_merge_agent_rewards(this->slots(), this->geometry(), config, out);
  }
  void count_agent_step(const MergeScenarioConfig& config, MergeMetrics& m) const {
    const auto& slots = this->slots();
    m.agent_time_s += config.step_length;
    for (int i = 0; i < num_nodes; ++i) {
      if (!slots.present(i)) continue;
      const auto si = static_cast<std::size_t>(i);
      m.speed_sum += slots.speed[si];
      ++m.speed_samples;
      if (!slots.av[si]) continue;
      m.av_distance_m += slots.speed[si] * config.step_length;
      m.av_lane_changes += slots.lane_changed[si] ? 1 : 0;
      m.lane_change_reversals += slots.lane_change_reversed[si] ? 1 : 0;
    }
  }
  bool done() const { return this->all_gone(); }
  /// Commands (lane changes and target speeds) the last apply_actions() sent to SUMO.
  int commands_sent() const { return commands_; }

 private:
  CommandStatus command(int slot, int action, const MergeScenarioConfig& config, MergeMetrics& metrics) {
    const auto s = static_cast<std::size_t>(slot);
    auto& slots = this->slots();
    const std::string& id = this->vehicle_id(slot);
    if (action == merge_faster || action == merge_slower) {
      const double step = action == merge_faster ? config.speed_step : -config.speed_step;
      Backend::Vehicle::setSpeed(id, std::clamp(slots.speed[s] + step, 0.0, config.main_speed_limit));
      slots.speed_set[s] = true;
      return CommandStatus::sent;
    }
    if (config.speed_hold == MergeSpeedHold::step && slots.speed_set[s]) {
      Backend::Vehicle::setSpeed(id, -1.0);  // back to SUMO's car following
      slots.speed_set[s] = false;
    }
    const int lane = slots.edge_lane[s];
    const int target = std::clamp(lane + (action == merge_left ? 1 : 0) - (action == merge_right ? 1 : 0), 0,
                                  slots.edge_lanes[s] - 1);
    if (target == lane) return CommandStatus::kept;
    if (config.mode == ControlMode::rl_safe && detail::lane_change_blocked<Backend>(id, target > lane ? 1 : -1)) {
      ++metrics.commands_blocked;
      return CommandStatus::dropped;
    }
    Backend::Vehicle::changeLane(id, target, config.step_length);
    return CommandStatus::sent;
  }

  int commands_ = 0;
};

/// The on-ramp merge with compile-time sizes `Sizes` (MergeSizes<...>).
template <class Sizes = DefaultMergeSizes>
struct MergeScenario {
  using sizes_type = Sizes;
  using config_type = MergeScenarioConfig;
  using metrics_type = MergeMetrics;
  using reward_terms_type = MergeRewardTerms;
  using slot_table_type = MergeSlotTable<Sizes>;
  template <class Backend>
  using model = MergeModel<Sizes, Backend>;

  static constexpr std::string_view name = "merge";
  static constexpr int num_nodes = Sizes::num_nodes;
  static constexpr int num_features = Sizes::num_features;
  static constexpr int num_actions = 5;
  static constexpr std::array<std::string_view, num_features> feature_names = detail::merge_feature_names<Sizes>();
  static constexpr std::array<std::string_view, num_actions> action_names{"keep", "left", "right", "faster", "slower"};
  static constexpr int no_op_action = 0;  // keep: no lane change, the target speed stays

  static ScenarioFiles prepare_files(const MergeScenarioConfig& config) {
    return prepare_merge_files(config, Sizes::num_main, Sizes::num_ramp, Sizes::num_main_lanes);
  }
};

}  // namespace grl::sumo
