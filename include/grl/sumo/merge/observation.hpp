#pragma once
// Slot table -> graph tensors of the merge: ego-only node features [v / main limit, X / road
// length, lane one-hot (acceleration lane, main lanes), from_ramp, to_merge_end, is_av], edges
// (self-loops, every AV–AV pair, AV–HV within sensing range) and the AV mask.

#include <grl/graph/observation.hpp>
#include <grl/sumo/merge/config.hpp>
#include <grl/sumo/merge/slot_table.hpp>

#include <cmath>
#include <cstddef>

namespace grl::sumo {

/// Writes `obs` from `slots` (no allocation: fixed-size Eigen storage). A neighbour is known
/// through edges only: no feature describes another vehicle. Empty and left slots are zero
/// rows without edges, mask 0.
template <class Sizes, int N, int F, class Scalar>
void build_merge_observation(const MergeSlotTable<Sizes>& slots, const MergeGeometry& geometry,
                             const MergeScenarioConfig& config, GraphObservation<N, F, Scalar>& obs) {
  static_assert(N == Sizes::num_nodes, "build_merge_observation: observation slots != scenario vehicles");
  static_assert(F == Sizes::num_features, "build_merge_observation: feature width != 2 + (lanes + 1) + 3");
  constexpr int lane0 = 2;
  constexpr int from_ramp = lane0 + Sizes::num_lane_features;
  constexpr int to_merge_end = from_ramp + 1;
  constexpr int is_av = from_ramp + 2;

  obs.clear();
  for (int i = 0; i < N; ++i) {
    if (!slots.present(i)) continue;
    const auto si = static_cast<std::size_t>(i);
    obs.features(i, 0) = static_cast<Scalar>(slots.speed[si] / config.main_speed_limit);
    obs.features(i, 1) = static_cast<Scalar>(slots.x[si] / geometry.road_length);
    obs.features(i, lane0 + slots.lane[si]) = Scalar(1);
    obs.features(i, from_ramp) = slots.from_ramp[si] ? Scalar(1) : Scalar(0);
    if (slots.on_acceleration_lane(i)) {
      obs.features(i, to_merge_end) = static_cast<Scalar>((geometry.acc_end - slots.x[si]) / geometry.acc_length());
    }
    obs.features(i, is_av) = slots.av[si] ? Scalar(1) : Scalar(0);
    obs.adjacency(i, i) = 1;
    obs.mask(i) = slots.av[si] ? 1 : 0;
  }
  for (int i = 0; i < N; ++i) {
    if (!slots.present(i)) continue;
    for (int j = i + 1; j < N; ++j) {
      if (!slots.present(j)) continue;
      const bool av_i = slots.av[static_cast<std::size_t>(i)];
      const bool av_j = slots.av[static_cast<std::size_t>(j)];
      const bool near = std::abs(slots.x[static_cast<std::size_t>(i)] - slots.x[static_cast<std::size_t>(j)]) <
                        config.sensing_range;
      if ((av_i && av_j) || (av_i != av_j && near)) {
        obs.adjacency(i, j) = 1;
        obs.adjacency(j, i) = 1;
      }
    }
  }
}

}  // namespace grl::sumo
