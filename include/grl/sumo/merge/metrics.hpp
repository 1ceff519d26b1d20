#pragma once
// What an episode of the on-ramp merge achieved, beyond what every scenario reports, and the
// column order a log writes it in.

#include <grl/sumo/metrics.hpp>

#include <limits>

namespace grl::sumo {

/// Episode metrics of the merge: departures, arrivals, merges and collisions count from the
/// episode start (warm-up included); steps, rewards, speeds, distances and actions count agent
/// steps only.
struct MergeMetrics : TrafficMetrics {
  int departed = 0;
  int arrived = 0;          ///< vehicles that left at out's end
  int ramp_vehicles = 0;    ///< ramp vehicles departed
  int merges = 0;           ///< ramp vehicles that reached a main lane
  int clean_merges = 0;     ///< of those, the ones that never stopped before
  int merge_failures = 0;   ///< ramp vehicles that stopped (< 0.1 m/s) on the ramp or the acceleration lane
  double ramp_delay_merged_s = 0.0;   ///< SUMO's time loss of the merged ramp vehicles, at their merge
  double ramp_delay_pending_s = 0.0;  ///< the current time loss of the ramp vehicles still unmerged
  double agent_time_s = 0.0;          ///< simulated time of the agent steps
  /// Actions requested for AVs that could act (on a normal edge), per action: 0 keep, 1 left,
  /// 2 right, 3 faster, 4 slower. All zero when SUMO steers the AVs.
  long actions_requested[5] = {0, 0, 0, 0, 0};
  /// Lane changes the rl_safe filter dropped because SUMO reported them blocked.
  long commands_blocked = 0;

  /// Ramp vehicles that reached the main road without stopping / ramp vehicles departed; 0
  /// before any departed.
  constexpr double merge_success() const { return ramp_vehicles > 0 ? static_cast<double>(clean_merges) / ramp_vehicles : 0.0; }
  /// Mean time loss (s) of the ramp vehicles, at their merge or now for those not merged; 0
  /// before any departed.
  constexpr double ramp_delay_s() const {
    return ramp_vehicles > 0 ? (ramp_delay_merged_s + ramp_delay_pending_s) / ramp_vehicles : 0.0;
  }
  /// Arrivals per hour of simulated agent time; 0 before any agent step.
  constexpr double throughput_vph() const { return agent_time_s > 0.0 ? arrived * 3600.0 / agent_time_s : 0.0; }
  constexpr long actions_total() const {
    return actions_requested[0] + actions_requested[1] + actions_requested[2] + actions_requested[3] +
           actions_requested[4];
  }
};

/// The merge's metrics by name, in a log's column order; v(name, value) with an int or a
/// double. Action shares are of actions_total(), NaN when no action was counted.
template <class Visitor>
constexpr void for_each_metric(const MergeMetrics& m, Visitor&& v) {
  v("collisions", m.collisions);
  v("emergency_brakes", m.emergency_brakes);
  v("lane_changes_per_km", m.lane_changes_per_km());
  v("lane_change_reversals", m.lane_change_reversals);
  v("mean_speed", m.mean_speed());
  v("merge_success", m.merge_success());
  v("ramp_delay_s", m.ramp_delay_s());
  v("throughput_vph", m.throughput_vph());
  const long total = m.actions_total();
  constexpr const char* share_names[5] = {"actions_keep", "actions_left", "actions_right", "actions_faster",
                                          "actions_slower"};
  for (int a = 0; a < 5; ++a) {
    v(share_names[a], total > 0 ? static_cast<double>(m.actions_requested[a]) / static_cast<double>(total)
                                : std::numeric_limits<double>::quiet_NaN());
  }
  v("commands_blocked", static_cast<int>(m.commands_blocked));
}

}  // namespace grl::sumo
