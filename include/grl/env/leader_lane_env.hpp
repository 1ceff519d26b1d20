#pragma once
// "Follow the leader": a SUMO-free multi-agent graph environment for tests and examples,
// learnable in seconds, with a known optimal return, in which the graph is the only source
// of the information an agent needs.
//
// Slots as in the ramp scenario: HVs first (slots 0..H-1), AVs after (slots H..H+V-1). Each
// episode a random subset of the AV slots is occupied (at least one AV), and each AV stays a
// random number of steps in [min_stay, max_stay]; then it leaves (zero row, no edges,
// mask 0). Every step each HV sits in a random lane 0..2 and each present AV is linked to
// one random HV, its leader. All AVs have the same features, so an AV can only learn its
// leader's lane through the edge: the best action of AV i is the lane index of its leader
// (action 0, 1 or 2 = "go to that lane"). One reward per step, shared by all: the fraction
// of present AVs that chose their leader's lane. So every step with an AV present is worth
// at most 1, the optimal return of an episode is the stay of its longest-staying AV
// (optimal_return()), and a uniformly random policy earns a third of it on average.
//
// Features (F = 8, the ramp layout [v, x, lane one-hot(3), intention one-hot(3)]):
// HV: [0.5, x, one-hot(lane), 0, 0, 0] with x uniform in [0, 1); AV: [1, 0, 0, 0, 0, 1, 0, 0].
// Adjacency: self-loops on present nodes, AV–leader edges (symmetric); no HV–HV or AV–AV edges.

#include <grl/env/environment.hpp>
#include <grl/graph/observation.hpp>
#include <grl/core/rng.hpp>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace grl {

struct LeaderLaneOptions {
  int min_stay = 5;   ///< fewest steps an AV stays
  int max_stay = 10;  ///< most steps an AV stays (the longest episode)
  int horizon = 0;    ///< > 0: the episode is truncated after this many steps
};

template <int NumAV, int NumHV, class Scalar = float>
class LeaderLaneEnv {
  static_assert(NumAV >= 1, "LeaderLaneEnv: needs at least one AV slot");
  static_assert(NumAV <= 62, "LeaderLaneEnv: at most 62 AV slots (the subset is drawn as one word)");
  static_assert(NumHV >= 1, "LeaderLaneEnv: needs at least one HV slot (the leaders)");

 public:
  static constexpr int num_nodes = NumHV + NumAV;
  static constexpr int num_features = 8;
  static constexpr int num_actions = 3;
  static constexpr int num_av = NumAV;
  static constexpr int num_hv = NumHV;
  using observation_type = GraphObservation<num_nodes, num_features, Scalar>;
  using actions_type = ActionVector<num_nodes>;

  explicit LeaderLaneEnv(LeaderLaneOptions options = {}) : options_(options) {
    if (options.min_stay < 1 || options.max_stay < options.min_stay) {
      throw std::invalid_argument("LeaderLaneEnv: stay range [" +
                                  std::to_string(options.min_stay) + ", " +
                                  std::to_string(options.max_stay) +
                                  "], expected 1 ≤ min_stay ≤ max_stay");
    }
    if (options.horizon < 0) {
      throw std::invalid_argument("LeaderLaneEnv: horizon " + std::to_string(options.horizon) +
                                  ", expected ≥ 0 (0 = none)");
    }
  }

  const observation_type& reset(std::uint64_t seed) {
    rng_.reseed(seed);
    step_ = 0;
    stay_.fill(0);
    // A uniformly random non-empty subset of AV slots.
    std::uint64_t subset = 0;
    while (subset == 0) subset = rng_.below(std::uint64_t{1} << NumAV);
    longest_ = 0;
    for (int k = 0; k < NumAV; ++k) {
      if ((subset >> k) & 1U) {
        stay_[k] = options_.min_stay +
                   static_cast<int>(rng_.below(
                       static_cast<std::uint64_t>(options_.max_stay - options_.min_stay + 1)));
        if (stay_[k] > longest_) longest_ = stay_[k];
      }
    }
    draw_scene();
    return obs_;
  }

  StepResult step(const actions_type& actions) {
    int present = 0;
    int right = 0;
    for (int k = 0; k < NumAV; ++k) {
      const int slot = NumHV + k;
      if (obs_.mask(slot) == 0) continue;
      ++present;
      if (actions(slot) < 0 || actions(slot) >= num_actions) {
        throw std::invalid_argument("LeaderLaneEnv::step: action " + std::to_string(actions(slot)) +
                                    " for slot " + std::to_string(slot) + ", expected 0..2");
      }
      right += actions(slot) == lane_[leader_[k]] ? 1 : 0;
    }
    if (present == 0) {
      throw std::logic_error("LeaderLaneEnv::step: the episode is over; call reset()");
    }
    StepResult result;
    result.reward = static_cast<double>(right) / present;
    ++step_;
    draw_scene();
    result.done = step_ >= longest_;
    result.truncated = !result.done && options_.horizon > 0 && step_ >= options_.horizon;
    return result;
  }

  const observation_type& observation() const { return obs_; }

  /// The best return of this episode (reset() decides it): one per step with an AV present.
  double optimal_return() const {
    const int steps = options_.horizon > 0 && options_.horizon < longest_ ? options_.horizon
                                                                           : longest_;
    return static_cast<double>(steps);
  }
  /// The optimal actions for the current observation (each AV takes its leader's lane).
  actions_type oracle_actions() const {
    actions_type a = actions_type::Ones();
    for (int k = 0; k < NumAV; ++k) {
      if (obs_.mask(NumHV + k) != 0) a(NumHV + k) = lane_[leader_[k]];
    }
    return a;
  }
  int steps() const { return step_; }

 private:
  void draw_scene() {
    obs_.clear();
    for (int h = 0; h < NumHV; ++h) {
      lane_[h] = static_cast<int>(rng_.below(3));
      obs_.features(h, 0) = Scalar(0.5);
      obs_.features(h, 1) = static_cast<Scalar>(rng_.uniform01());
      obs_.features(h, 2 + lane_[h]) = Scalar(1);
      obs_.adjacency(h, h) = 1;
    }
    for (int k = 0; k < NumAV; ++k) {
      if (stay_[k] <= step_) continue;  // not in this episode, or already left
      const int slot = NumHV + k;
      leader_[k] = static_cast<int>(rng_.below(NumHV));
      obs_.features(slot, 0) = Scalar(1);
      obs_.features(slot, 5) = Scalar(1);
      obs_.adjacency(slot, slot) = 1;
      obs_.adjacency(slot, leader_[k]) = 1;
      obs_.adjacency(leader_[k], slot) = 1;
      obs_.mask(slot) = 1;
    }
  }

  LeaderLaneOptions options_;
  Rng rng_{1};
  observation_type obs_;
  std::array<int, NumHV> lane_{};
  std::array<int, NumAV> leader_{};
  std::array<int, NumAV> stay_{};
  int step_ = 0;
  int longest_ = 0;
};

static_assert(GraphEnvironment<LeaderLaneEnv<2, 2>>,
              "LeaderLaneEnv must satisfy grl::GraphEnvironment");

}  // namespace grl
