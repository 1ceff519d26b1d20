#pragma once
// Run-time values of the ramp scenario (docs/semantics.md). Free of libsumo so that
// configuration code and its tests build without SUMO; the environment is <grl/sumo/ramp/libsumo.hpp>.

#include <grl/core/fields.hpp>
#include <grl/sumo/control_mode.hpp>
#include <grl/sumo/sumo_options.hpp>

#include <array>
#include <concepts>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace grl::sumo {

struct RewardWeights {
  double intention = 3.0;       ///< w_I
  double average_speed = 0.8;   ///< w_AS
  double lane_change = 0.05;    ///< w_LC
  double collision = 0.8;       ///< w_C
};

struct RampScenarioConfig {
  // Geometry (m).
  double highway_length = 500.0;
  std::array<double, 2> ramp_positions{200.0, 400.0};
  double ramp_length = 100.0;
  double highway_speed_limit = 20.0;  ///< m/s, the reference network's
  double ramp_speed_limit = 7.0;

  // Vehicles: counts are compile-time in the adapter; these are the speeds and inflows.
  double hv_max_speed = 60.0 / 3.6;  ///< paper: 60 km/h
  double av_max_speed = 75.0 / 3.6;  ///< paper: 75 km/h
  double hv_inflow = 0.3;            ///< veh/s
  double av_inflow = 0.15;           ///< veh/s per AV group (one group per ramp)

  // Graph.
  double sensing_range = 20.0;  ///< AV–HV edge when the HV is within this distance (m)
  bool hv_hv_edges = false;     ///< the reference code's extra HV–HV edges within range

  // Reward.
  RewardWeights weights{};
  int lane_change_window = 50;  ///< steps: a second change within it is penalised
  /// Training signal only: added to an AV's own reward share (compute_agent_rewards) when it
  /// takes its own off-ramp, subtracted when it leaves the highway elsewhere. The paper's
  /// reward has no exit term; the team reward and every logged reward leave it out.
  double agent_exit_bonus = 0.0;
  /// Training signal only, like agent_exit_bonus: subtracted from an AV's own reward share for
  /// each lane change it makes; no part of the team total or of any logged reward.
  double agent_lane_change_cost = 0.0;
  /// Training signal only, likewise: subtracted from an AV's own reward share for each onset
  /// of its braking harder than emergency_brake_decel.
  double agent_hard_brake_cost = 0.0;
  /// s: an AV's lane change is held back (it keeps its lane) when it would come sooner than
  /// this after the AV's previous change; 0: a change may follow every step (the paper).
  double min_lane_change_interval = 0.0;

  /// m/s²: a vehicle braking harder than this counts as an emergency brake (a passenger car's
  /// normal maximum deceleration in SUMO; its emergency deceleration is 9 m/s²).
  double emergency_brake_decel = 4.5;

  // Episode.
  int warmup_steps = 100;
  int horizon = 2500;
  double step_length = 0.1;  ///< s

  // Lane-change modes (SUMO bit fields). AVs under RL use 512 (only TraCI requests, safe gaps).
  int hv_lane_change_mode = 513;        ///< reference HVs: FLOW's only_strategic_safe
  int av_rule_lane_change_mode = 1617;  ///< rule-based AVs: FLOW's no_cooperative_safe (LC2013)

  /// More options for SUMO at every episode's load, e.g. {"--fcd-output", "fcd.xml"} or
  /// {"--collision.stoptime", "5"}. The options grl sets itself and those that make SUMO
  /// wait or stop are refused (refused_sumo_options, validate()).
  std::vector<std::string> sumo_options{};

  ControlMode mode = ControlMode::rl;
  std::uint64_t seed = 1;
  std::string work_dir = "grl-sumo";  ///< generated scenario files and the netconvert cache
  std::string netconvert = "netconvert";  ///< program that builds the network (PATH lookup)
};

/// The most one flow or all of them together may insert (veh/s): 3 lanes × 1 800 veh/h.
inline constexpr double max_flow_inflow = 1.5;

/// The field table of RewardWeights (grl/core/fields.hpp): magnitudes, the reward applies the signs.
template <class W, class Visitor>
  requires std::same_as<std::remove_const_t<W>, RewardWeights>
void for_each_field(W& w, Visitor&& v) {
  v.real("intention", w.intention, fields::Range::non_negative());
  v.real("average_speed", w.average_speed, fields::Range::non_negative());
  v.real("lane_change", w.lane_change, fields::Range::non_negative());
  v.real("collision", w.collision, fields::Range::non_negative());
}

/// The field table of RampScenarioConfig, in the order configuration files list it. `mode`
/// is no field: the caller sets it per phase (training, test, baseline).
template <class C, class Visitor>
  requires std::same_as<std::remove_const_t<C>, RampScenarioConfig>
void for_each_field(C& c, Visitor&& v) {
  using fields::IntRange;
  using fields::Range;
  // Physical ranges: a road SUMO can build and a flow it can insert on the paper's 3 lanes
  // (1 800 veh/h a lane, so at most 1.5 veh/s per flow; together: validate()).
  v.real("highway_length", c.highway_length, Range{50.0, 20'000.0});  // m
  v.pair("ramp_positions", c.ramp_positions, Range::finite());  // 0 < first < second < length: validate()
  v.real("ramp_length", c.ramp_length, Range{10.0, 10'000.0});  // m
  v.real("highway_speed_limit", c.highway_speed_limit, Range{1.0, 70.0});  // m/s
  v.real("ramp_speed_limit", c.ramp_speed_limit, Range{1.0, 70.0});
  v.real("hv_max_speed", c.hv_max_speed, Range{1.0, 70.0});
  v.real("av_max_speed", c.av_max_speed, Range{1.0, 70.0});
  v.real("hv_inflow", c.hv_inflow, Range{0.01, max_flow_inflow});  // veh/s
  v.real("av_inflow", c.av_inflow, Range{0.01, max_flow_inflow});
  v.real("sensing_range", c.sensing_range, Range{0.0, 1'000.0});  // m
  v.flag("hv_hv_edges", c.hv_hv_edges);
  v.nested("weights", c.weights);
  v.real("agent_exit_bonus", c.agent_exit_bonus, Range::non_negative());
  v.real("agent_lane_change_cost", c.agent_lane_change_cost, Range::non_negative());
  v.real("agent_hard_brake_cost", c.agent_hard_brake_cost, Range::non_negative());
  v.real("min_lane_change_interval", c.min_lane_change_interval, Range{0.0, 3'600.0});  // s
  v.integer("lane_change_window", c.lane_change_window, IntRange{0, 1'000'000});
  v.real("emergency_brake_decel", c.emergency_brake_decel, Range{0.1, 100.0});  // m/s²
  v.integer("warmup_steps", c.warmup_steps, IntRange{0, 1'000'000});
  v.integer("horizon", c.horizon, IntRange{1, 100'000'000});
  v.real("step_length", c.step_length, Range{0.001, 10.0});  // s; SUMO's resolution is 1 ms
  v.integer("hv_lane_change_mode", c.hv_lane_change_mode, IntRange{0, 4095});  // SUMO bit fields
  v.integer("av_rule_lane_change_mode", c.av_rule_lane_change_mode, IntRange{0, 4095});
  v.integer("seed", c.seed, IntRange::at_least(0));
  v.text("work_dir", c.work_dir, "a directory path");
  v.text("netconvert", c.netconvert, "a program name or path");
  v.strings("sumo_options", c.sumo_options);
}

/// The `paper` preset (the default).
inline RampScenarioConfig paper_preset() { return RampScenarioConfig{}; }

/// The `reference_code` preset: the TorchGRL/FLOW values.
inline RampScenarioConfig reference_code_preset() {
  RampScenarioConfig c;
  c.hv_max_speed = 10.0;
  c.av_max_speed = 14.0;
  c.hv_inflow = 0.2;
  c.av_inflow = 0.1;
  c.hv_hv_edges = true;
  return c;
}

}  // namespace grl::sumo
