#pragma once
// Run-time values of the on-ramp merge (docs/semantics.md, "The merge scenario"). Free of
// libsumo so that configuration code and its tests build without SUMO; the environment is
// <grl/sumo/merge/libsumo.hpp>.

#include <grl/core/fields.hpp>
#include <grl/sumo/control_mode.hpp>
#include <grl/sumo/sumo_options.hpp>

#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace grl::sumo {

/// The traffic levels of the merge: each sets the main-road and ramp inflows.
enum class MergeDensity : std::uint8_t { easy, medium, hard };
inline constexpr std::array<std::string_view, 3> merge_density_names{"easy", "medium", "hard"};

/// The inflows a density stands for.
struct MergeInflows {
  double main_per_lane = 0.0;  ///< veh/h per main lane
  double ramp = 0.0;           ///< veh/h on the ramp
};

/// easy: free flow; medium: merging needs gaps; hard: near what LC2013 alone carries
/// (docs/semantics.md has the measured table).
constexpr MergeInflows density_inflows(MergeDensity d) {
  switch (d) {
    case MergeDensity::easy: return {800.0, 300.0};
    case MergeDensity::medium: return {1500.0, 500.0};
    case MergeDensity::hard: return {2000.0, 900.0};
  }
  return {};
}

/// A lane's capacity (veh/h): no inflow key may exceed it.
inline constexpr double merge_lane_capacity = 2200.0;

/// How long a faster / slower target speed lasts. `step`: one agent step; the next keep or
/// lane request hands the AV back to SUMO's car following, so an AV slows down only while it
/// keeps asking. `held`: until the next faster / slower, so one slower at a crawl stops the AV
/// for good (on the development seeds such AVs blocked the road until the horizon).
enum class MergeSpeedHold : std::uint8_t { step, held };
inline constexpr std::array<std::string_view, 2> merge_speed_hold_names{"step", "held"};

/// What the reward's speed term measures in the merge zone each step. `loss`: the time its
/// vehicles lose, Σ (v_i / main limit − 1) × step_length (vehicle-seconds, ≤ 0), so a policy
/// gains by draining the zone faster. `level`: its mean v / main limit (≥ 0), which pays for
/// every step a vehicle stays in the zone, so a slower drain that makes the episode last
/// longer earns more (docs/experiments.md, §10).
enum class MergeSpeedTerm : std::uint8_t { loss, level };
inline constexpr std::array<std::string_view, 2> merge_speed_term_names{"loss", "level"};

/// How reward_assignment=per_agent splits what no single AV did (the speed term, the HVs' and
/// departed vehicles' merges, collisions and brakes) over the AVs. `even`: 1/n each, n the AVs
/// on the road, so an AV's own action moves its share by little beside the noise of the other
/// AVs' actions. `nearby`: each vehicle's part (its time loss, its merge, collision and brake)
/// goes in equal parts to the AVs within sensing_range of it (|X_i − X_j| < sensing_range, the
/// AV itself included), evenly to all when none is or the vehicle has left: an AV is charged
/// for the traffic around it, which its actions and its graph neighbours' decide. Both add up
/// to the team reward; `nearby` needs speed_term=loss (the level is no sum over vehicles).
enum class MergeAgentShare : std::uint8_t { even, nearby };
inline constexpr std::array<std::string_view, 2> merge_agent_share_names{"even", "nearby"};

struct MergeRewardWeights {
  double speed = 1.0;            ///< the speed term (speed_term): per vehicle-second lost, or per step of free flow
  double merge = 1.0;            ///< per ramp vehicle reaching a main lane
  double collision = 10.0;       ///< per vehicle entering a collision
  double emergency_brake = 1.0;  ///< per hard-braking onset (any vehicle)
  double lane_change = 0.1;      ///< per AV lane change: stops oscillating between lanes
};

struct MergeScenarioConfig {
  // Geometry (m): in -> acc (the acceleration lane beside the main lanes) -> out; ramp -> acc.
  double in_length = 200.0;
  double acc_length = 100.0;
  double out_length = 300.0;
  double ramp_length = 150.0;
  double main_speed_limit = 30.0;  ///< m/s, also both vTypes' maxSpeed
  double ramp_speed_limit = 20.0;

  // Traffic: the vehicle counts are compile-time (MergeSizes); these set the inflows.
  MergeDensity density = MergeDensity::medium;
  double main_inflow = 0.0;  ///< veh/h per main lane; 0: the density's (effective_main_inflow)
  double ramp_inflow = 0.0;  ///< veh/h; 0: the density's (effective_ramp_inflow)
  double av_share = 0.3;     ///< AVs per road = round(av_share x the road's vehicles)

  // Actions and graph.
  double speed_step = 2.0;       ///< m/s: faster / slower move the AV's target speed by this
  MergeSpeedHold speed_hold = MergeSpeedHold::step;
  double sensing_range = 50.0;   ///< AV–HV edge when |X_i − X_j| is below this (m)
  /// SUMO's lane-change mode of the AVs under grl's control (rl, rl_safe). 512: only the
  /// agent's requests, executed with safe gaps (an AV on the acceleration lane that never asks
  /// to go left stops at its end); 513 adds LC2013's strategic changes where no request
  /// conflicts, so a ramp AV merges by itself before the lane ends and the agent's lane
  /// requests and speeds shape when and where.
  int av_lane_change_mode = 512;

  // Reward.
  MergeRewardWeights weights{};
  MergeSpeedTerm speed_term = MergeSpeedTerm::loss;
  MergeAgentShare agent_share = MergeAgentShare::even;  ///< the per-AV split (reward_assignment=per_agent)
  /// The reward's zone starts this far before the acceleration lane (m) and ends zone_after
  /// beyond its end: at the default geometry the whole road (in_length, out_length), ramp
  /// included. A narrower zone leaves a queue upstream of it free of charge, and learned
  /// policies held traffic back there (docs/experiments.md, §10).
  double zone_before = 200.0;
  double zone_after = 300.0;
  /// m/s²: a vehicle braking harder than this counts as an emergency brake (a passenger car's
  /// normal maximum deceleration in SUMO; its emergency deceleration is 9 m/s²).
  double emergency_brake_decel = 4.5;

  // Episode.
  int warmup_steps = 10;
  int horizon = 2500;  ///< agent steps: easy's 16 ramp vehicles need ≈ 200 s to arrive and leave
  double step_length = 0.1;  ///< s

  /// More options for SUMO at every episode's load; those grl sets itself and those that
  /// make SUMO wait or stop are refused (refused_sumo_options, validate()).
  std::vector<std::string> sumo_options{};

  ControlMode mode = ControlMode::rl;
  std::uint64_t seed = 1;
  std::string work_dir = "grl-sumo";      ///< generated scenario files and the netconvert cache
  std::string netconvert = "netconvert";  ///< program that builds the network (PATH lookup)
};

/// The main-road inflow in force (veh/h per lane): main_inflow, or the density's when 0.
inline double effective_main_inflow(const MergeScenarioConfig& c) {
  return c.main_inflow > 0.0 ? c.main_inflow : density_inflows(c.density).main_per_lane;
}
/// The ramp inflow in force (veh/h): ramp_inflow, or the density's when 0.
inline double effective_ramp_inflow(const MergeScenarioConfig& c) {
  return c.ramp_inflow > 0.0 ? c.ramp_inflow : density_inflows(c.density).ramp;
}

/// The density named `name`; throws grl::ParameterError naming the key and the names.
inline MergeDensity merge_density_from_name(std::string_view name) {
  for (std::size_t i = 0; i < merge_density_names.size(); ++i)
    if (merge_density_names[i] == name) return static_cast<MergeDensity>(i);
  throw ParameterError("grl::sumo: MergeScenarioConfig", "density", "\"" + std::string(name) + "\"",
                       "one of " + fields::choice_list(merge_density_names));
}

/// How many vehicles of each kind an episode has (the flows' `number`s).
struct MergeCounts {
  int main_hv = 0, main_av = 0, ramp_hv = 0, ramp_av = 0;
};

/// AVs on a road = round(av_share × the road's vehicles); the rest are HVs.
inline MergeCounts merge_counts(int num_main, int num_ramp, double av_share) {
  MergeCounts n;
  n.main_av = static_cast<int>(std::lround(av_share * num_main));
  n.ramp_av = static_cast<int>(std::lround(av_share * num_ramp));
  n.main_hv = num_main - n.main_av;
  n.ramp_hv = num_ramp - n.ramp_av;
  return n;
}

/// The field table of MergeRewardWeights: magnitudes, the reward applies the signs.
template <class W, class Visitor>
  requires std::same_as<std::remove_const_t<W>, MergeRewardWeights>
void for_each_field(W& w, Visitor&& v) {
  using fields::Range;
  v.real("speed", w.speed, Range::non_negative());
  v.real("merge", w.merge, Range::non_negative());
  v.real("collision", w.collision, Range::non_negative());
  v.real("emergency_brake", w.emergency_brake, Range::non_negative());
  v.real("lane_change", w.lane_change, Range::non_negative());
}

/// The field table of MergeScenarioConfig, in the order configuration files list it. `mode`
/// is no field: the caller sets it per phase (training, test, baseline).
template <class C, class Visitor>
  requires std::same_as<std::remove_const_t<C>, MergeScenarioConfig>
void for_each_field(C& c, Visitor&& v) {
  using fields::IntRange;
  using fields::Range;
  v.real("in_length", c.in_length, Range{50.0, 10'000.0});  // m
  v.real("acc_length", c.acc_length, Range{20.0, 2'000.0});
  v.real("out_length", c.out_length, Range{50.0, 10'000.0});
  v.real("ramp_length", c.ramp_length, Range{30.0, 10'000.0});
  v.real("main_speed_limit", c.main_speed_limit, Range{1.0, 70.0});  // m/s
  v.real("ramp_speed_limit", c.ramp_speed_limit, Range{1.0, 70.0});
  v.choice("density", c.density, merge_density_names);
  v.real("main_inflow", c.main_inflow, Range{0.0, merge_lane_capacity});  // veh/h; 0: the density's
  v.real("ramp_inflow", c.ramp_inflow, Range{0.0, merge_lane_capacity});
  v.real("av_share", c.av_share, Range::unit());
  v.real("speed_step", c.speed_step, Range{0.0, 70.0, true, false});  // m/s
  v.choice("speed_hold", c.speed_hold, merge_speed_hold_names);
  v.real("sensing_range", c.sensing_range, Range{0.0, 1'000.0});      // m
  v.integer("av_lane_change_mode", c.av_lane_change_mode, IntRange{0, 4095});  // SUMO's 12-bit lane-change mode
  v.nested("weights", c.weights);
  v.choice("speed_term", c.speed_term, merge_speed_term_names);
  v.choice("agent_share", c.agent_share, merge_agent_share_names);
  v.real("zone_before", c.zone_before, Range{0.0, 10'000.0});  // m
  v.real("zone_after", c.zone_after, Range{0.0, 10'000.0});
  v.real("emergency_brake_decel", c.emergency_brake_decel, Range{0.1, 100.0});  // m/s²
  v.integer("warmup_steps", c.warmup_steps, IntRange{0, 1'000'000});
  v.integer("horizon", c.horizon, IntRange{1, 100'000'000});
  v.real("step_length", c.step_length, Range{0.001, 10.0});  // s; SUMO's resolution is 1 ms
  v.integer("seed", c.seed, IntRange::at_least(0));
  v.text("work_dir", c.work_dir, "a directory path");
  v.text("netconvert", c.netconvert, "a program name or path");
  v.strings("sumo_options", c.sumo_options);
}

}  // namespace grl::sumo
