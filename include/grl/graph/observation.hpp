#pragma once
// One scene as a graph with a fixed number of node slots: what an environment emits each
// step, what the replay buffer stores and what the agent acts on.

#include <Eigen/Core>

#include <cstdint>

namespace grl {

/// A graph observation with N node slots and F features per node.
///
/// Slot semantics are the environment's (the ramp scenario: HV k in slot k, AV k in slot
/// N_HV + k, stable for the whole episode). An empty slot has a zero feature row, no edges
/// (not even a self-loop) and mask 0.
///
/// @tparam N       node slots (compile time: shapes are checked when networks are composed)
/// @tparam F       features per node
/// @tparam Scalar  feature type
template <int N, int F, class Scalar = float>
struct GraphObservation {
  static_assert(N > 0, "GraphObservation: N (node slots) must be positive");
  static_assert(F > 1, "GraphObservation: F (features per node) must be at least 2");

  static constexpr int num_nodes = N;
  static constexpr int num_features = F;
  using scalar_type = Scalar;
  using features_type = Eigen::Matrix<Scalar, N, F, Eigen::RowMajor>;
  using adjacency_type = Eigen::Matrix<std::uint8_t, N, N>;
  using mask_type = Eigen::Array<std::uint8_t, N, 1>;

  /// Node features, one row per slot (row-major: a node's features are contiguous).
  features_type features = features_type::Zero();
  /// Unnormalised 0/1 adjacency, symmetric, with a self-loop on every present node.
  adjacency_type adjacency = adjacency_type::Zero();
  /// RL filter: 1 where the slot holds an agent that acts and learns, else 0.
  mask_type mask = mask_type::Zero();

  void clear() {
    features.setZero();
    adjacency.setZero();
    mask.setZero();
  }

  friend bool operator==(const GraphObservation& a, const GraphObservation& b) {
    return a.features == b.features && a.adjacency == b.adjacency && (a.mask == b.mask).all();
  }
};

/// One discrete action per node slot; entries of slots with mask 0 are ignored.
template <int N>
using ActionVector = Eigen::Array<std::int32_t, N, 1>;

}  // namespace grl
