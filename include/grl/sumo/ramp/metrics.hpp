#pragma once
// What an episode of the ramp scenario achieved, beyond what every scenario reports.

#include <grl/sumo/metrics.hpp>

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

  int wrong_exits() const { return wrong_ramp_exits + highway_end_exits; }
  /// Mean speed of AVs on the highway over the agent steps (m/s); 0 before any sample.
  double mean_av_speed() const { return av_speed_samples > 0 ? av_speed_sum / static_cast<double>(av_speed_samples) : 0.0; }
  long actions_total() const { return actions_requested[0] + actions_requested[1] + actions_requested[2]; }
};

}  // namespace grl::sumo
