#pragma once
// Slot table -> graph tensors: node features [V/Vmax, X/L, lane one-hot, intention one-hot],
// adjacency (self-loops, AV-AV, AV-HV within sensing range, optional HV-HV) and RL mask.

#include <grl/graph/observation.hpp>
#include <grl/sumo/ramp/config.hpp>
#include <grl/sumo/ramp/slot_table.hpp>

#include <cmath>

namespace grl::sumo {

/// Writes `obs` from `slots` (no allocation: fixed-size Eigen storage).
///
/// Speeds are normalised by the vehicle's own class maximum (hv_max_speed / av_max_speed),
/// X by highway_length. Slots that are empty or left are zero rows without edges, mask 0.
/// Two vehicles are "within range" when |X_i - X_j| < sensing_range (the reference's `< 20`).
template <class Sizes, int N, int F, class Scalar>
void build_observation(const SlotTable<Sizes>& slots, const RampScenarioConfig& config,
                       GraphObservation<N, F, Scalar>& obs) {
  static_assert(N == Sizes::num_nodes, "build_observation: observation slots != scenario vehicles");
  static_assert(F == Sizes::num_features, "build_observation: feature width != 2 + lanes + intentions");
  constexpr int lane0 = 2;
  constexpr int intention0 = 2 + Sizes::num_lanes;

  obs.clear();
  for (int i = 0; i < N; ++i) {
    if (!slots.present(i)) continue;
    const auto si = static_cast<std::size_t>(i);
    const bool av = SlotTable<Sizes>::is_av(i);
    const double vmax = av ? config.av_max_speed : config.hv_max_speed;
    obs.features(i, 0) = static_cast<Scalar>(slots.speed[si] / vmax);
    obs.features(i, 1) = static_cast<Scalar>(slots.x[si] / config.highway_length);
    obs.features(i, lane0 + slots.lane[si]) = Scalar(1);
    obs.features(i, intention0 + (av ? 1 + slots.ramp[si] : 0)) = Scalar(1);
    obs.adjacency(i, i) = 1;
    obs.mask(i) = av ? 1 : 0;
  }
  for (int i = 0; i < N; ++i) {
    if (!slots.present(i)) continue;
    for (int j = i + 1; j < N; ++j) {
      if (!slots.present(j)) continue;
      const bool av_i = SlotTable<Sizes>::is_av(i);
      const bool av_j = SlotTable<Sizes>::is_av(j);
      const bool near = std::abs(slots.x[static_cast<std::size_t>(i)] -
                                 slots.x[static_cast<std::size_t>(j)]) < config.sensing_range;
      const bool edge = (av_i && av_j) || ((av_i != av_j) && near) ||
                        (!av_i && !av_j && config.hv_hv_edges && near);
      if (edge) {
        obs.adjacency(i, j) = 1;
        obs.adjacency(j, i) = 1;
      }
    }
  }
}

}  // namespace grl::sumo
