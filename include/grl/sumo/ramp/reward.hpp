#pragma once
// The ramp scenario's reward, R = w_I R_I + w_AS R_AS - w_LC P_LC - w_C P_C, each term kept
// separately (docs/semantics.md; the intention term follows the reference code's formula).

#include <grl/sumo/ramp/config.hpp>
#include <grl/sumo/ramp/slot_table.hpp>

#include <Eigen/Core>

namespace grl::sumo {

/// One step's reward terms (unweighted) and their weighted sum.
struct RewardTerms {
  double intention = 0.0;      ///< R_I
  double average_speed = 0.0;  ///< R_AS: mean v / av_max_speed over AVs on the highway
  double lane_change = 0.0;    ///< P_LC: AVs that changed lane within the window of their last change
  double collision = 0.0;      ///< P_C: vehicles that entered a collision this step
  double total = 0.0;          ///< weighted sum
};

/// Intention reward of one AV bound for `ramp`, on highway edge `segment` (the edge before ramp
/// r is edge r) in `lane` at `x`. Before its own ramp: val = (x_ramp - x) / segment length;
/// lane 0 earns +val, the leftmost lane costs -(1 - val). In lane 0 before an earlier ramp it
/// earns val - 1 (the reference's penalty for hugging the wrong exit lane).
inline double intention_reward(int ramp, int segment, int lane, int num_lanes, double x,
                               const RampScenarioConfig& config) {
  if (segment < 0 || segment > ramp) return 0.0;
  const auto s = static_cast<std::size_t>(segment);
  const double start = segment == 0 ? 0.0 : config.ramp_positions[s - 1];
  const double val = (config.ramp_positions[s] - x) / (config.ramp_positions[s] - start);
  if (segment == ramp) {
    if (lane == 0) return val;
    if (lane == num_lanes - 1) return -(1.0 - val);
    return 0.0;
  }
  return lane == 0 ? val - 1.0 : 0.0;
}

/// Reward terms of the state in `slots` after a step; `new_collisions` vehicles entered a
/// collision during it.
template <class Sizes>
RewardTerms compute_reward(const SlotTable<Sizes>& slots, const RampScenarioConfig& config,
                           int new_collisions) {
  RewardTerms t;
  int avs = 0;
  for (int i = Sizes::num_hv; i < Sizes::num_nodes; ++i) {
    if (!slots.present(i)) continue;
    const auto si = static_cast<std::size_t>(i);
    ++avs;
    t.average_speed += slots.speed[si] / config.av_max_speed;
    t.intention += intention_reward(slots.ramp[si], slots.segment[si], slots.lane[si],
                                    Sizes::num_lanes, slots.x[si], config);
    if (slots.lane_change_penalised[si]) t.lane_change += 1.0;
  }
  if (avs > 0) t.average_speed /= avs;
  t.collision = new_collisions;
  const RewardWeights& w = config.weights;
  t.total = w.intention * t.intention + w.average_speed * t.average_speed -
            w.lane_change * t.lane_change - w.collision * t.collision;
  return t;
}

/// The step's team reward split over the AVs present after it, so that the shares add up to
/// RewardTerms::total (up to rounding): AV i gets
///   w_I R_I,i + w_AS v_i / (v_max,AV n) − w_LC P_LC,i − w_C (C_i + C_other / n),
/// n the AVs present, C_i = 1 when AV i entered a collision, C_other the other vehicles that
/// did (HVs, AVs that already left). Every other slot gets 0, except that an AV that left the
/// highway in this step gets ±agent_exit_bonus (+ at its own ramp), an AV that changed lane
/// pays agent_lane_change_cost and one that began braking hard agent_hard_brake_cost (all 0 by
/// default, and no part of the team total: training signals the paper's reward lacks). With the team reward every AV
/// is credited with every other AV's terms; this share is what AV i's own state and action
/// move (the per_agent reward assignment of grl-train).
template <class Sizes, class Scalar>
void compute_agent_rewards(const SlotTable<Sizes>& slots, const RampScenarioConfig& config,
                           Eigen::Array<Scalar, Sizes::num_nodes, 1>& out) {
  out.setZero();
  int avs = 0;
  int shared_collisions = 0;
  for (int i = 0; i < Sizes::num_nodes; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const bool own = SlotTable<Sizes>::is_av(i) && slots.present(i);
    avs += own ? 1 : 0;
    shared_collisions += (slots.collided[si] && !own) ? 1 : 0;
  }
  const RewardWeights& w = config.weights;
  const double n = avs;  // read only for present AVs, so never 0 where it divides
  for (int i = Sizes::num_hv; i < Sizes::num_nodes; ++i) {
    const auto si = static_cast<std::size_t>(i);
    if (!slots.present(i)) {
      out(i) = static_cast<Scalar>(config.agent_exit_bonus * slots.exit_event[si]);
      continue;
    }
    const double r =
        w.intention * intention_reward(slots.ramp[si], slots.segment[si], slots.lane[si], Sizes::num_lanes,
                                       slots.x[si], config) +
        w.average_speed * slots.speed[si] / (config.av_max_speed * n) -
        w.lane_change * (slots.lane_change_penalised[si] ? 1.0 : 0.0) -
        config.agent_lane_change_cost * (slots.lane_changed[si] ? 1.0 : 0.0) -
        config.agent_hard_brake_cost * (slots.hard_brake[si] ? 1.0 : 0.0) -
        w.collision * ((slots.collided[si] ? 1.0 : 0.0) + shared_collisions / n);
    out(i) = static_cast<Scalar>(r);
  }
}

}  // namespace grl::sumo
