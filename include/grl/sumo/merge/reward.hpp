#pragma once
// The merge's reward, R = w_s speed + w_m merges − w_c collisions − w_b brakes − w_lc changes
// (speed: the zone's time loss or its speed level, MergeSpeedTerm),
// each term kept (docs/semantics.md, "The merge scenario"), and its split over the AVs.

#include <grl/sumo/merge/config.hpp>
#include <grl/sumo/merge/slot_table.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstddef>

namespace grl::sumo {

/// One step's reward terms (unweighted) and their weighted sum.
struct MergeRewardTerms {
  double speed = 0.0;            ///< the speed term of the merge zone (MergeSpeedTerm; 0 when it is empty)
  double merges = 0.0;           ///< ramp vehicles that reached a main lane this step
  double collision = 0.0;        ///< vehicles that entered a collision this step
  double emergency_brake = 0.0;  ///< hard-braking onsets this step (every vehicle)
  double lane_change = 0.0;      ///< AV lane changes this step
  double total = 0.0;            ///< weighted sum
};

/// True when X lies in the merge zone [acc_start − zone_before, acc_end + zone_after].
inline bool in_merge_zone(double x, const MergeGeometry& g, const MergeScenarioConfig& c) {
  return x >= g.acc_start - c.zone_before && x <= g.acc_end + c.zone_after;
}

/// Reward terms of the state in `slots` after a step; `new_collisions` vehicles entered a
/// collision during it.
template <class Sizes>
MergeRewardTerms compute_merge_reward(const MergeSlotTable<Sizes>& slots, const MergeGeometry& geometry,
                                      const MergeScenarioConfig& config, int new_collisions) {
  MergeRewardTerms t;
  int in_zone = 0;
  double speed_sum = 0.0;
  for (int i = 0; i < Sizes::num_nodes; ++i) {
    const auto si = static_cast<std::size_t>(i);
    t.emergency_brake += slots.hard_brake[si] ? 1.0 : 0.0;
    if (!slots.present(i)) continue;
    if (in_merge_zone(slots.x[si], geometry, config)) {
      speed_sum += slots.speed[si];
      ++in_zone;
    }
    t.merges += slots.merged[si] ? 1.0 : 0.0;
    t.lane_change += (slots.av[si] && slots.lane_changed[si]) ? 1.0 : 0.0;
  }
  if (in_zone > 0)
    t.speed = config.speed_term == MergeSpeedTerm::level
                  ? speed_sum / (in_zone * config.main_speed_limit)
                  : (speed_sum / config.main_speed_limit - in_zone) * config.step_length;
  t.collision = new_collisions;
  const MergeRewardWeights& w = config.weights;
  t.total = w.speed * t.speed + w.merge * t.merges - w.collision * t.collision -
            w.emergency_brake * t.emergency_brake - w.lane_change * t.lane_change;
  return t;
}

namespace detail {

/// Slot i's merge, collision and hard brake this step, weighted.
template <class Sizes>
double event_part(const MergeSlotTable<Sizes>& slots, std::size_t i, const MergeRewardWeights& w) {
  auto one = [](bool b) { return b ? 1.0 : 0.0; };
  return w.merge * one(slots.merged[i]) - w.collision * one(slots.collided[i]) -
         w.emergency_brake * one(slots.hard_brake[i]);
}

/// AV i's own part of the step's reward: its merge, collision, hard brake and lane change.
template <class Sizes>
double own_share(const MergeSlotTable<Sizes>& slots, std::size_t i, const MergeRewardWeights& w) {
  return event_part(slots, i, w) - w.lane_change * (slots.lane_changed[i] ? 1.0 : 0.0);
}

/// agent_share=nearby: adds to `out` each vehicle's part of the shared reward (its time loss
/// in the zone; for a vehicle that is no AV on the road also its merge, collision and brake),
/// split equally over the AVs within sensing_range of it; returns the parts no AV was near
/// (and those of departed vehicles), which the caller splits evenly.
template <class Sizes, class Scalar>
double add_nearby_shares(const MergeSlotTable<Sizes>& slots, const MergeGeometry& geometry,
                         const MergeScenarioConfig& config, Eigen::Array<Scalar, Sizes::num_nodes, 1>& out) {
  const MergeRewardWeights& w = config.weights;
  double unclaimed = 0.0;
  for (int j = 0; j < Sizes::num_nodes; ++j) {
    const auto sj = static_cast<std::size_t>(j);
    const bool present = slots.present(j);
    double part = 0.0;
    if (present && in_merge_zone(slots.x[sj], geometry, config))
      part += w.speed * (slots.speed[sj] / config.main_speed_limit - 1.0) * config.step_length;
    if (!slots.present_av(j)) part += event_part(slots, sj, w);
    if (part == 0.0) continue;
    auto near_j = [&](int i) {
      return slots.present_av(i) && std::abs(slots.x[static_cast<std::size_t>(i)] - slots.x[sj]) < config.sensing_range;
    };
    int near = 0;
    if (present)
      for (int i = 0; i < Sizes::num_nodes; ++i) near += near_j(i) ? 1 : 0;
    if (near == 0) {
      unclaimed += part;
      continue;
    }
    const double each = part / near;
    for (int i = 0; i < Sizes::num_nodes; ++i)
      if (near_j(i)) out(i) += static_cast<Scalar>(each);
  }
  return unclaimed;
}

}  // namespace detail

/// The step's team reward split over the AVs present after it, so that the shares add up to
/// MergeRewardTerms::total (up to rounding): AV i gets its own merge, collision, brake and
/// lane change, plus its share (agent_share) of the speed term and of the other vehicles'
/// merges, collisions and brakes (the others are HVs and vehicles that left): 1/n each (n the
/// AVs present), or by who was near each vehicle. Every other slot gets 0.
template <class Sizes, class Scalar>
void compute_merge_agent_rewards(const MergeSlotTable<Sizes>& slots, const MergeGeometry& geometry,
                                 const MergeScenarioConfig& config, Eigen::Array<Scalar, Sizes::num_nodes, 1>& out) {
  out.setZero();
  if (config.agent_share == MergeAgentShare::nearby) {
    int avs = 0;
    for (int i = 0; i < Sizes::num_nodes; ++i) avs += slots.present_av(i) ? 1 : 0;
    if (avs == 0) return;
    const double unclaimed = detail::add_nearby_shares(slots, geometry, config, out) / avs;
    for (int i = 0; i < Sizes::num_nodes; ++i)
      if (slots.present_av(i))
        out(i) += static_cast<Scalar>(unclaimed + detail::own_share(slots, static_cast<std::size_t>(i), config.weights));
    return;
  }
  const MergeRewardTerms team = compute_merge_reward(slots, geometry, config, 0);
  int avs = 0;
  double shared_merges = 0.0, shared_collisions = 0.0, shared_brakes = 0.0;
  for (int i = 0; i < Sizes::num_nodes; ++i) {
    const auto si = static_cast<std::size_t>(i);
    if (slots.present_av(i)) {
      ++avs;
      continue;
    }
    shared_merges += slots.merged[si] ? 1.0 : 0.0;
    shared_collisions += slots.collided[si] ? 1.0 : 0.0;
    shared_brakes += slots.hard_brake[si] ? 1.0 : 0.0;
  }
  if (avs == 0) return;
  const MergeRewardWeights& w = config.weights;
  const double n = avs;
  const double shared = (w.speed * team.speed + w.merge * shared_merges - w.collision * shared_collisions -
                         w.emergency_brake * shared_brakes) / n;
  for (int i = 0; i < Sizes::num_nodes; ++i)
    if (slots.present_av(i)) out(i) = static_cast<Scalar>(shared + detail::own_share(slots, static_cast<std::size_t>(i), w));
}

/// The merge's reward terms by name, as the logs write them (reward = Σ weight × term).
template <class Visitor>
constexpr void for_each_term(const MergeRewardTerms& t, Visitor&& v) {
  v("reward_speed", t.speed);
  v("reward_merge", t.merges);
  v("penalty_collision", t.collision);
  v("penalty_emergency_brake", t.emergency_brake);
  v("penalty_lane_change", t.lane_change);
}

}  // namespace grl::sumo
