#pragma once
// What an episode of the ramp scenario achieved, beyond what every scenario reports.

#include <grl/sumo/metrics.hpp>

#include <cstdint>
#include <limits>

namespace grl::sumo {

/// Episode metrics of the ramp: exits and collisions count from the episode start (warm-up
/// included); steps, rewards and the AV speed count agent steps only.
struct EpisodeMetrics : TrafficMetrics {
  int departed_hv = 0;
  int departed_av = 0;
  int own_ramp_exits = 0;      ///< AVs that took their own off-ramp
  int wrong_ramp_exits = 0;    ///< AVs that took the other off-ramp
  int highway_end_exits = 0;   ///< AVs that missed their ramp and drove to the highway's end
  double av_speed_sum = 0.0;   ///< m/s, over (AV on the highway, agent step) pairs
  long av_speed_samples = 0;
  /// Actions requested for AVs that could act (on the highway, outside a junction), per
  /// action: 0 left, 1 straight, 2 right. All zero when SUMO steers the AVs.
  long actions_requested[3] = {0, 0, 0};
  /// Lane changes the rl_safe filter dropped because SUMO reported them blocked.
  long commands_blocked = 0;

  constexpr int wrong_exits() const { return wrong_ramp_exits + highway_end_exits; }
  /// Mean speed of AVs on the highway over the agent steps (m/s); 0 before any sample.
  constexpr double mean_av_speed() const { return av_speed_samples > 0 ? av_speed_sum / static_cast<double>(av_speed_samples) : 0.0; }
  constexpr long actions_total() const { return actions_requested[0] + actions_requested[1] + actions_requested[2]; }
};

/// The ramp's metrics by name, as grl-train's logs write them (integers stay integers):
/// exits, collisions, the shares of the requested actions (NaN when SUMO steered the AVs),
/// the rl_safe filter's drops, then the measures every scenario reports.
template <class Visitor>
constexpr void for_each_metric(const EpisodeMetrics& m, Visitor&& v) {
  const long total = m.actions_total();
  const auto share = [&](int a) {
    return total > 0 ? static_cast<double>(m.actions_requested[a]) / static_cast<double>(total)
                     : std::numeric_limits<double>::quiet_NaN();
  };
  v("own_ramp_exits", std::int64_t{m.own_ramp_exits});
  v("wrong_exits", std::int64_t{m.wrong_exits()});
  v("collisions", std::int64_t{m.collisions});
  v("actions_left", share(0));
  v("actions_straight", share(1));
  v("actions_right", share(2));
  v("commands_blocked", std::int64_t{m.commands_blocked});
  v("emergency_brakes", std::int64_t{m.emergency_brakes});
  v("lane_changes_per_km", m.lane_changes_per_km());
  v("lane_change_reversals", std::int64_t{m.lane_change_reversals});
  v("mean_speed", m.mean_speed());
}

}  // namespace grl::sumo
