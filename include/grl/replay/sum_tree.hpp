#pragma once
// A sum tree over non-negative weights at positions 0..capacity−1 (the priorities of
// proportional prioritized replay, Schaul et al. 2016): set() is O(log n), the total is the
// root, and find(u) returns the position whose interval [prefix, prefix + weight) holds u.
//
// Layout: a complete binary tree in one array, node k's children at 2k and 2k+1, the root at
// 1, position i's leaf at leaves + i (leaves a power of two). Every inner node is recomputed
// as left + right whenever a leaf below it changes, so inner sums are a function of the
// leaves alone: no drift from incremental updates, and a tree rebuilt from its leaves (a
// checkpoint) samples exactly as the original. The leaves grow by doubling as positions are
// first set (nothing of the capacity up front, like the replay's chunks); once the highest
// position has been set, set() never allocates again.

#include <grl/core/fields.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace grl {

class SumTree {
 public:
  /// `capacity`: the number of positions, ≥ 1.
  explicit SumTree(std::int64_t capacity) : capacity_(capacity) {
    if (capacity < 1 || capacity > (std::int64_t{1} << 40)) {
      throw std::invalid_argument("SumTree: capacity " + std::to_string(capacity) + ", expected 1.." +
                                  std::to_string(std::int64_t{1} << 40));
    }
  }

  std::int64_t capacity() const { return capacity_; }
  /// Leaves allocated so far (a power of two, or 0 before the first set()).
  std::int64_t leaves() const { return leaves_; }
  /// The sum of all weights (0 when none is set).
  double total() const { return leaves_ == 0 ? 0.0 : nodes_[1]; }

  double get(std::int64_t i) const {
    check_position(i, "get");
    return i < leaves_ ? nodes_[static_cast<std::size_t>(leaves_ + i)] : 0.0;
  }

  /// Sets position i's weight (finite, ≥ 0) and the sums above it.
  void set(std::int64_t i, double weight) {
    check_position(i, "set");
    if (!(weight >= 0.0) || !std::isfinite(weight)) {
      throw std::invalid_argument("SumTree::set: weight " + fields::format_number(weight) + " at position " +
                                  std::to_string(i) + ", expected a finite number >= 0");
    }
    if (i >= leaves_) {
      if (weight == 0.0) return;  // unallocated leaves are 0 already
      grow(i + 1);
    }
    auto k = static_cast<std::size_t>(leaves_ + i);
    nodes_[k] = weight;
    for (k >>= 1; k >= 1; k >>= 1) nodes_[k] = nodes_[2 * k] + nodes_[2 * k + 1];
  }

  /// The position i with prefix(i) <= u < prefix(i) + weight(i), where prefix(i) is the sum
  /// of the weights before i; u is clamped to [0, total()], and a u at or beyond the total
  /// (rounding) gives the last position of nonzero weight. Never returns a position of weight
  /// 0. Requires total() > 0.
  std::int64_t find(double u) const {
    if (!(total() > 0.0)) throw std::logic_error("SumTree::find: every weight is 0");
    if (!(u > 0.0)) u = 0.0;  // also NaN
    std::size_t k = 1;
    const auto first_leaf = static_cast<std::size_t>(leaves_);
    // Invariant: node k has a positive sum. Its sum is left + right rounded, so a positive
    // node has a positive child, and the descent only enters positive children.
    while (k < first_leaf) {
      const double left = nodes_[2 * k];
      if (u < left || !(nodes_[2 * k + 1] > 0.0)) {
        k = 2 * k;
      } else {
        u -= left;
        k = 2 * k + 1;
      }
    }
    return static_cast<std::int64_t>(k - first_leaf);
  }

  /// Every weight 0 (the storage is kept).
  void clear() { std::fill(nodes_.begin(), nodes_.end(), 0.0); }

  /// Replaces the weights by `weights` (positions 0..weights.size()−1; the rest 0), each
  /// finite and ≥ 0; O(n). Throws std::invalid_argument naming the first bad one, leaving the
  /// tree unchanged.
  void assign(std::span<const double> weights) {
    if (static_cast<std::int64_t>(weights.size()) > capacity_) {
      throw std::invalid_argument("SumTree::assign: " + std::to_string(weights.size()) +
                                  " weights, expected at most the capacity " + std::to_string(capacity_));
    }
    for (std::size_t i = 0; i < weights.size(); ++i) {
      if (!(weights[i] >= 0.0) || !std::isfinite(weights[i])) {
        throw std::invalid_argument("SumTree::assign: weight " + fields::format_number(weights[i]) + " at position " +
                                    std::to_string(i) + ", expected a finite number >= 0");
      }
    }
    clear();
    if (weights.empty()) return;
    if (static_cast<std::int64_t>(weights.size()) > leaves_) grow(static_cast<std::int64_t>(weights.size()));
    std::copy(weights.begin(), weights.end(), nodes_.begin() + leaves_);
    for (auto k = static_cast<std::size_t>(leaves_) - 1; k >= 1; --k) nodes_[k] = nodes_[2 * k] + nodes_[2 * k + 1];
  }

 private:
  void check_position(std::int64_t i, const char* what) const {
    if (i < 0 || i >= capacity_) {
      throw std::out_of_range(std::string("SumTree::") + what + ": position " + std::to_string(i) +
                              ", expected 0.." + std::to_string(capacity_ - 1));
    }
  }

  /// Leaves for at least `positions` positions: the next power of two, copying the old
  /// leaves and recomputing the sums (an old root gains zero siblings: x + 0 = x).
  void grow(std::int64_t positions) {
    std::int64_t leaves = std::max<std::int64_t>(leaves_, 1);
    while (leaves < positions) leaves *= 2;
    std::vector<double> nodes(static_cast<std::size_t>(2 * leaves), 0.0);
    for (std::int64_t i = 0; i < leaves_; ++i) {
      nodes[static_cast<std::size_t>(leaves + i)] = nodes_[static_cast<std::size_t>(leaves_ + i)];
    }
    for (auto k = static_cast<std::size_t>(leaves) - 1; k >= 1; --k) nodes[k] = nodes[2 * k] + nodes[2 * k + 1];
    nodes_ = std::move(nodes);
    leaves_ = leaves;
  }

  std::int64_t capacity_;
  std::int64_t leaves_ = 0;
  std::vector<double> nodes_;  ///< 2 × leaves: [0] unused, [1] the root
};

}  // namespace grl
