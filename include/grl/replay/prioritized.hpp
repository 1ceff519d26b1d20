#pragma once
// How a batch is drawn from a ReplayBuffer: uniformly, or by proportional prioritized replay
// (Schaul et al. 2016). A sampler picks the ring positions of a batch (and their importance
// weights); the buffer then loads the transitions there (ReplayBuffer::load_sample).
//
// Prioritized, per stored transition j with priority p_j (docs/semantics.md):
//   P(j) = p_j^α / Σ_k p_k^α                    (a SumTree holds the p_j^α)
//   w_j  = (N · P(j))^−β / max_{i in batch} w_i  (N: transitions stored; w ≤ 1, the
//                                                  largest 1: pfrl's default, 'batch')
//   β    = β0 + (1 − β0) · min(1, step / beta_steps)   (β = 1 when beta_steps = 0)
// A new transition gets the largest priority seen so far (1 at first), so it is replayed at
// least once soon; after an update each replayed transition gets p = |δ| + ε, where |δ| is the
// largest |TD error| over its present AV slots (the agent's choice, rl/agent.hpp). Batches
// are stratified: the total is cut into `batch` equal segments and one position is drawn in
// each. Sampling and priority updates allocate nothing once the tree has grown to the ring.

#include <grl/core/rng.hpp>
#include <grl/replay/priority_options.hpp>
#include <grl/replay/replay_buffer.hpp>
#include <grl/replay/sum_tree.hpp>
#include <grl/core/fields.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>

namespace grl {

/// Uniform over the stored transitions (ReplayBuffer::draw); every weight 1.
template <int N, int F, class Scalar = float>
class UniformSampler {
 public:
  using buffer_type = ReplayBuffer<N, F, Scalar>;
  using sample_type = ReplaySample<N, F, Scalar>;
  static constexpr bool prioritized = false;

  void after_push(const buffer_type&) {}
  /// Fills out.indices (out.size() positions, with replacement); `step` is not used.
  void draw(const buffer_type& buffer, Rng& rng, sample_type& out, std::int64_t /*step*/) const {
    if (buffer.empty()) throw std::logic_error("UniformSampler::draw: the buffer is empty");
    for (int i = 0; i < out.size(); ++i) out.indices[static_cast<std::size_t>(i)] = buffer.draw(rng);
  }
  /// The importance weights of the first `b` transitions drawn: none (every weight 1).
  std::span<const Scalar> weights(const sample_type&, int /*b*/) const { return {}; }
  /// The TD errors of the transitions drawn: not needed.
  void update_priorities(std::span<const std::int64_t>, std::span<const double>) {}
  void clear() {}
};

template <int N, int F, class Scalar = float>
class PrioritizedSampler {
 public:
  using buffer_type = ReplayBuffer<N, F, Scalar>;
  using sample_type = ReplaySample<N, F, Scalar>;
  static constexpr bool prioritized = true;

  /// `capacity`: the buffer's. Throws ParameterError (a std::invalid_argument) naming an
  /// option outside its range (PriorityOptions' field table).
  PrioritizedSampler(std::int64_t capacity, const PriorityOptions& o) : tree_(capacity), options_(o) {
    for_each_field(options_, fields::RangeCheck("PrioritizedSampler"));
  }

  /// Keeps the priorities in step with a push: its transition gets the largest priority so
  /// far, the newest state (no transition; it may have overwritten one) none.
  void after_push(const buffer_type& buffer) {
    tree_.set(buffer.newest_position(), 0.0);
    tree_.set(buffer.last_pushed_position(), std::pow(max_priority_, options_.alpha));
  }

  /// β at agent step `step`.
  double beta(std::int64_t step) const {
    if (options_.beta_steps == 0) return 1.0;
    const double f = std::min(1.0, static_cast<double>(step) / static_cast<double>(options_.beta_steps));
    return options_.beta + (1.0 - options_.beta) * f;
  }

  /// Fills out.indices and out.weights: one position per segment of the priority total
  /// (stratified), the weights normalised by the batch's largest. With P(j) = q_j / total
  /// (q = p^α, the tree's leaves) that is w_j = (N·P(j))^−β / (N·P_min)^−β = (q_j / q_min)^−β,
  /// q_min the smallest leaf in the batch: N and the total cancel, and w ≤ 1 exactly.
  void draw(const buffer_type& buffer, Rng& rng, sample_type& out, std::int64_t step) const {
    const double total = tree_.total();
    if (buffer.empty() || !(total > 0.0)) throw std::logic_error("PrioritizedSampler::draw: the buffer is empty");
    const int b = out.size();
    const double segment = total / static_cast<double>(b);
    double smallest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < b; ++i) {
      const std::int64_t p = tree_.find(segment * (static_cast<double>(i) + rng.uniform01()));
      out.indices[static_cast<std::size_t>(i)] = p;
      smallest = std::min(smallest, tree_.get(p));
    }
    const double exponent = -beta(step);
    for (int i = 0; i < b; ++i) {
      const auto r = static_cast<std::size_t>(i);
      out.weights[r] = static_cast<Scalar>(std::pow(tree_.get(out.indices[r]) / smallest, exponent));
    }
  }

  /// The importance weights of the first `b` transitions drawn (out.weights, set by draw()).
  std::span<const Scalar> weights(const sample_type& s, int b) const {
    return std::span<const Scalar>(s.weights).first(static_cast<std::size_t>(b));
  }

  /// Sets p = |δ| + ε for each position (|δ| ≥ 0 per transition). A non-finite |δ| (a
  /// diverged network) gets the largest priority so far: the tree stays valid, and the loss
  /// reports the divergence.
  void update_priorities(std::span<const std::int64_t> positions, std::span<const double> errors) {
    if (positions.size() != errors.size()) {
      throw std::invalid_argument("PrioritizedSampler::update_priorities: " + std::to_string(positions.size()) +
                                  " positions, " + std::to_string(errors.size()) + " errors");
    }
    for (std::size_t i = 0; i < positions.size(); ++i) {
      double p = std::abs(errors[i]) + options_.epsilon;
      if (!std::isfinite(p)) p = max_priority_;
      max_priority_ = std::max(max_priority_, p);
      tree_.set(positions[i], std::pow(p, options_.alpha));
    }
  }

  /// Every priority 0 and the largest back to 1 (with an emptied buffer).
  void clear() {
    tree_.clear();
    max_priority_ = 1.0;
  }

  const SumTree& tree() const { return tree_; }
  const PriorityOptions& options() const { return options_; }
  /// The largest p = |δ| + ε so far (before α), which new transitions get.
  double max_priority() const { return max_priority_; }

  /// Replaces the state by `max_priority` and the leaves p^α of positions
  /// 0..leaves.size()−1 (for persistence, replay/persist.hpp checks them first).
  void restore(double max_priority, std::span<const double> leaves) {
    tree_.assign(leaves);
    max_priority_ = max_priority;
  }

 private:
  SumTree tree_;
  PriorityOptions options_;
  double max_priority_ = 1.0;
};

}  // namespace grl
