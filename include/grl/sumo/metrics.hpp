#pragma once
// What every scenario reports per episode (the field's measures: collisions, emergency
// brakes, lane changes per AV-km, mean speed) and what happened in the last simulation step.
// A scenario's own metrics derive from TrafficMetrics.

#include <array>
#include <climits>
#include <cmath>
#include <cstddef>

namespace grl::sumo {

/// Counts from the episode start; steps, rewards, speeds, distances and lane changes count
/// agent steps only (after the warm-up); collisions and emergency brakes count every step.
struct TrafficMetrics {
  int steps = 0;               ///< agent steps taken (after the warm-up)
  double total_reward = 0.0;   ///< sum of the agent steps' rewards
  int collisions = 0;          ///< vehicles that entered a collision (a two-car crash counts 2)
  /// Onsets of hard braking: a vehicle whose acceleration fell below −emergency_brake_decel
  /// (it counts again only after it braked more gently in between).
  int emergency_brakes = 0;
  int av_lane_changes = 0;     ///< lane changes of AVs between two normal edges' lanes
  /// AV lane changes back: the opposite direction of the AV's previous change, at most
  /// reversal_window_s after it (the zig-zag a passenger feels).
  int lane_change_reversals = 0;
  double av_distance_m = 0.0;  ///< distance the AVs drove (speed × step length)
  double speed_sum = 0.0;      ///< m/s, over (vehicle on the road, agent step) pairs
  long speed_samples = 0;

  static constexpr double reversal_window_s = 5.0;

  /// Mean speed of every vehicle on the road over the agent steps (m/s); 0 before any sample.
  constexpr double mean_speed() const { return speed_samples > 0 ? speed_sum / static_cast<double>(speed_samples) : 0.0; }
  /// AV lane changes per AV-km driven; 0 before the AVs drove any distance.
  constexpr double lane_changes_per_km() const { return av_distance_m > 0.0 ? av_lane_changes / (av_distance_m / 1000.0) : 0.0; }
};

/// Counts hard-braking onsets per slot: a slot counts when its acceleration falls below
/// −threshold and did not in the step before. The acceleration is the speed's change over the
/// step, which is what SUMO's Vehicle::getAcceleration reports (0 in a vehicle's first step),
/// so the count costs no getter beyond the speed every scenario reads anyway.
template <int N>
class HardBrakeCounter {
 public:
  void clear() {
    braking_.fill(false);
    have_speed_.fill(false);
  }
  /// Records slot `slot`'s speed (m/s) after a step of `step_length` s; true at an onset.
  bool record(int slot, double speed, double step_length, double threshold) {
    const auto s = static_cast<std::size_t>(slot);
    const double acceleration = have_speed_[s] ? (speed - speed_[s]) / step_length : 0.0;
    speed_[s] = speed;
    have_speed_[s] = true;
    // A vehicle braking at exactly the threshold (SUMO's car at its normal maximum
    // deceleration, 4.5 m/s², the default) brakes no harder than it: the speeds' rounding
    // (Δv / step differs from 4.5 in the last bits either way) must not decide.
    const bool now = acceleration < -threshold - tolerance;
    const bool onset = now && !braking_[s];
    braking_[s] = now;
    return onset;
  }
  static constexpr double tolerance = 1e-6;  ///< m/s²

  /// The slot left the road: its state starts afresh.
  void forget(int slot) {
    braking_[static_cast<std::size_t>(slot)] = false;
    have_speed_[static_cast<std::size_t>(slot)] = false;
  }

 private:
  std::array<double, static_cast<std::size_t>(N)> speed_{};
  std::array<bool, static_cast<std::size_t>(N)> have_speed_{};
  std::array<bool, static_cast<std::size_t>(N)> braking_{};
};

/// Each slot's last lane change (simulation step and direction): how long ago the previous
/// change was when the next one comes, and whether the next one goes back.
template <int N>
class LaneChangeHistory {
 public:
  struct Change {
    int steps_since_previous;  ///< simulation steps since the slot's previous change (huge if none)
    bool reversal;             ///< opposite to the previous change, within the reversal window
  };
  LaneChangeHistory() { clear(); }
  void clear() {
    step_.fill(never);
    direction_.fill(0);
  }
  /// Slot `slot` moved from lane `from` to lane `to` in simulation step `step` of
  /// `step_length` s.
  Change record(int slot, int from, int to, int step, double step_length) {
    const auto s = static_cast<std::size_t>(slot);
    const int direction = to > from ? 1 : -1;
    const int since = step - step_[s];
    // Steps, not seconds, so that a change exactly reversal_window_s later counts.
    const auto window = static_cast<int>(std::lround(TrafficMetrics::reversal_window_s / step_length));
    const Change change{since, direction_[s] == -direction && since <= window};
    step_[s] = step;
    direction_[s] = direction;
    return change;
  }
  /// Simulation steps from slot `slot`'s last change to step `step` (huge if it has none).
  int steps_since(int slot, int step) const { return step - step_[static_cast<std::size_t>(slot)]; }

 private:
  static constexpr int never = INT_MIN / 2;  // far enough back that `step - never` cannot overflow
  std::array<int, static_cast<std::size_t>(N)> step_{};
  std::array<int, static_cast<std::size_t>(N)> direction_{};
};

/// Events of the last simulation step: steps without any are the steady state.
struct StepEvents {
  int departed = 0;
  int arrived = 0;     ///< arrivals libsumo reports (the end of a road)
  int exited = 0;      ///< vehicles that left the scenario's roads another way (an off-ramp)
  int rerouted = 0;    ///< routes set by the scenario
  int colliding = 0;   ///< vehicles libsumo reports in collision
  bool any() const { return departed + arrived + exited + rerouted + colliding > 0; }
};

}  // namespace grl::sumo
