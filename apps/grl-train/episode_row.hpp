#pragma once
// One row of train.csv / test.csv (and the JSONL twins): the columns and their order.

#include <grl/io/metrics_log.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace grl::train {

inline std::vector<std::string> episode_columns() {
  return {"episode",         "reward",          "reward_intention", "reward_speed",
          "penalty_lane_change", "penalty_collision", "loss",       "average_q",
          "steps",           "own_ramp_exits",  "wrong_exits",      "collisions",
          "actions_left",    "actions_straight", "actions_right",   "commands_blocked",
          "epsilon",         "wall_seconds"};
}

struct EpisodeRow {
  std::int64_t episode = 0;  ///< 1-based within its phase
  double reward = 0.0;       ///< sum over the episode's agent steps of the weighted reward
  // The unweighted terms summed over the episode (reward = Σ w·term).
  double reward_intention = 0.0;
  double reward_speed = 0.0;
  double penalty_lane_change = 0.0;
  double penalty_collision = 0.0;
  double loss = std::nan("");       ///< mean over the episode's updates; empty without one
  double average_q = std::nan("");  ///< mean max-Q of the greedy acts; empty without one
  std::int64_t steps = 0;           ///< agent steps (the warm-up is not counted)
  std::int64_t own_ramp_exits = 0;
  std::int64_t wrong_exits = 0;
  std::int64_t collisions = 0;
  // Shares of the actions requested for AVs that could act (sum 1); empty when SUMO steers.
  double actions_left = std::nan("");
  double actions_straight = std::nan("");
  double actions_right = std::nan("");
  std::int64_t commands_blocked = 0;  ///< lane changes dropped by the rl_safe filter
  double epsilon = 0.0;             ///< ε at the episode's end (1 during the random phase)
  double wall_seconds = 0.0;

  std::array<io::MetricValue, 18> values() const {
    return {episode, reward, reward_intention, reward_speed, penalty_lane_change,
            penalty_collision, loss, average_q, steps, own_ramp_exits, wrong_exits,
            collisions, actions_left, actions_straight, actions_right, commands_blocked,
            epsilon, wall_seconds};
  }
};

}  // namespace grl::train
