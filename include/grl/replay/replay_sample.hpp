#pragma once
// The batch a replay sample is written into: preallocated by the caller, filled row by row by
// ReplayBuffer::load_sample (replay/replay_buffer.hpp), so sampling allocates nothing.

#include <grl/graph/observation.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace grl {

/// Preallocated output of ReplayBuffer::sample: `size()` transitions (s, a, r, s', done);
/// `agent_rewards[i]` holds each slot's reward (the shared r in every slot when the
/// transition was pushed with one reward for all). With n-step returns r is the discounted
/// return G over the walk, s' the state it bootstraps from, and `bootstrap_steps` says per
/// slot over how many steps (γ^m) it bootstraps.
template <int N, int F, class Scalar = float>
struct ReplaySample {
  using observation_type = GraphObservation<N, F, Scalar>;

  explicit ReplaySample(int max_batch)
      : states(check(max_batch)), next_states(max_batch), actions(max_batch),
        rewards(max_batch), agent_rewards(max_batch), done(max_batch), indices(max_batch),
        bootstrap_steps(max_batch), weights(max_batch, Scalar(1)), size_(max_batch) {}

  int size() const { return size_; }
  int max_size() const { return static_cast<int>(states.size()); }
  void resize(int b) {
    if (b < 1 || b > max_size()) {
      throw std::invalid_argument("ReplaySample::resize: batch " + std::to_string(b) +
                                  ", expected 1.." + std::to_string(max_size()));
    }
    size_ = b;
  }

  std::vector<observation_type> states;
  std::vector<observation_type> next_states;
  std::vector<ActionVector<N>> actions;
  std::vector<Scalar> rewards;
  std::vector<Eigen::Array<Scalar, N, 1>> agent_rewards;
  std::vector<std::uint8_t> done;  ///< 1: s' is terminal (truncation is not)
  std::vector<std::int64_t> indices;  ///< ring positions of the transitions (their s)
  /// Per slot: m, the steps between s and the s' it bootstraps from (its target adds
  /// γ^m · Q(s')); 0: no bootstrap (absent in s, its AV left before s', or s' terminal).
  std::vector<std::array<std::uint8_t, N>> bootstrap_steps;
  /// Importance-sampling weight of each transition in the loss: 1 unless a prioritized
  /// sampler drew the batch.
  std::vector<Scalar> weights;

 private:
  static std::size_t check(int max_batch) {
    if (max_batch < 1) {
      throw std::invalid_argument("ReplaySample: max_batch " + std::to_string(max_batch) +
                                  ", expected ≥ 1");
    }
    return static_cast<std::size_t>(max_batch);
  }
  int size_;
};

}  // namespace grl
