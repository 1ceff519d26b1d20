#pragma once
// Exploration of the DQN agents: a random phase of `random_steps` steps, uniform over all A
// actions (the reference code sampled only two of the three), then ε-greedy with ε constant
// or linear in the steps since the random phase; joint (the reference's: with probability ε
// the whole action vector is random) or per agent (each present slot draws its own coin).

#include <grl/graph/observation.hpp>
#include <grl/rl/parameters.hpp>
#include <grl/core/rng.hpp>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace grl {

class Exploration {
 public:
  explicit Exploration(const AgentParameters& p) : Exploration(validated(p)) {}
  explicit Exploration(const ValidParameters& p)
      : random_steps_(p->random_steps), start_(p->epsilon_start), end_(p->epsilon_end),
        decay_(p->epsilon_decay_steps), mode_(p->exploration) {}

  bool in_random_phase(std::int64_t step) const { return step < random_steps_; }

  /// ε at agent step `step` (1 during the random phase).
  double epsilon(std::int64_t step) const {
    if (in_random_phase(step)) return 1.0;
    const std::int64_t t = step - random_steps_;
    if (decay_ == 0 || t >= decay_) return end_;
    return start_ + (end_ - start_) * static_cast<double>(t) / static_cast<double>(decay_);
  }

  /// Replaces entries of `actions` (greedy on entry) for present slots as the phase says.
  template <int N>
  void apply(std::int64_t step, int num_actions, const Eigen::Array<std::uint8_t, N, 1>& mask,
             Rng& rng, ActionVector<N>& actions) const {
    const auto a = static_cast<std::uint64_t>(num_actions);
    auto draw_all = [&] {
      for (int n = 0; n < N; ++n) {
        if (mask(n) != 0) actions(n) = static_cast<std::int32_t>(rng.below(a));
      }
    };
    if (in_random_phase(step)) {
      draw_all();
      return;
    }
    const double eps = epsilon(step);
    if (mode_ == ExplorationMode::joint) {
      if (rng.uniform01() < eps) draw_all();
      return;
    }
    for (int n = 0; n < N; ++n) {
      if (mask(n) != 0 && rng.uniform01() < eps) actions(n) = static_cast<std::int32_t>(rng.below(a));
    }
  }

 private:
  std::int64_t random_steps_;
  double start_;
  double end_;
  std::int64_t decay_;
  ExplorationMode mode_;
};

}  // namespace grl
