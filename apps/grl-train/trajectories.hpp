#pragma once
// What grl-train --trajectories keeps of a test or evaluation episode besides SUMO's FCD
// output: one actions.csv row per present AV and agent step, with the action the policy
// asked for, what became of it, and the lane before and after the step.
//
//   step,time,slot,vehicle,requested,applied,lane_before,lane_after,outcome
//   step: agent step from 1; time: the fcd.xml timestep (s) of the state the action was
//   chosen in; requested: the action's index (the ramp's 0 left, 1 straight, 2 right; the
//   merge's 0 keep, 1 left, 2 right, 3 faster, 4 slower); applied: 0 when the safety filter
//   (rl_safe) dropped the lane change or it came too soon after the AV's previous one, else 1; lanes: the slot table's (ramp: 0 = rightmost;
//   merge: 0 = the ramp or the acceleration lane, 1 + i = main lane i), lane_after -1 when the
//   vehicle left the road in that step; outcome: sent (the change went to SUMO), kept (no
//   change to make: straight, or no lane beyond the road's edge), blocked (dropped) or held
//   (within the ramp's min_lane_change_interval of the AV's previous change).
//
// The rows are the requests test.csv counts (actions_*, commands_blocked): an AV inside a
// junction cannot act and has none, and neither has an HV or a baseline whose AVs SUMO steers.

#include <grl/sumo/slots.hpp>

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>

namespace grl::train {

template <class Env>
class ActionRecorder {
 public:
  static constexpr const char* header = "step,time,slot,vehicle,requested,applied,lane_before,lane_after,outcome\n";

  void begin() {
    text_ = header;
    step_ = 0;
  }

  void before_step(const Env& env, const typename Env::actions_type& a) {
    ++step_;
    // SUMO's clock already reads the next step here; one step back is the FCD timestep that
    // shows the state the action was chosen in.
    time_ = env.simulation_time() - env.config().step_length;
    const auto& slots = env.slots();
    for (int n = 0; n < Env::num_nodes; ++n) {
      const auto s = static_cast<std::size_t>(n);
      present_[s] = slots.present(n);
      lane_before_[s] = slots.lane[s];
      requested_[s] = a(n);
    }
  }

  void after_step(const Env& env) {
    const auto& slots = env.slots();
    char line[160];
    for (int n = 0; n < Env::num_nodes; ++n) {
      const auto s = static_cast<std::size_t>(n);
      const auto command = slots.command[s];
      if (!present_[s] || command == sumo::CommandStatus::none) continue;
      const bool dropped = command == sumo::CommandStatus::dropped;
      const bool held = command == sumo::CommandStatus::held;
      const char* outcome = dropped ? "blocked" : held ? "held" : command == sumo::CommandStatus::sent ? "sent" : "kept";
      const int lane_after = slots.present(n) ? slots.lane[s] : -1;
      std::snprintf(line, sizeof line, "%lld,%.2f,%d,%s,%d,%d,%d,%d,%s\n", static_cast<long long>(step_), time_, n,
                    env.vehicle_id(n).c_str(), requested_[s], dropped || held ? 0 : 1, lane_before_[s], lane_after, outcome);
      text_ += line;
    }
  }

  const std::string& csv() const { return text_; }

 private:
  std::string text_;
  long long step_ = 0;
  double time_ = 0.0;
  std::array<bool, Env::num_nodes> present_{};
  std::array<int, Env::num_nodes> lane_before_{};
  std::array<int, Env::num_nodes> requested_{};
};

}  // namespace grl::train
