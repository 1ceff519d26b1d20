#pragma once
// Run-time values of the ramp scenario (docs/semantics.md). Free of libsumo so that
// configuration code and its tests build without SUMO; the adapter is <grl/sumo/ramp_env.hpp>.

#include <grl/core/fields.hpp>

#include <array>
#include <concepts>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace grl::sumo {

enum class ControlMode : std::uint8_t {
  rl,          ///< training: AV lane changes come from the agent (lane-change mode 512)
  rl_safe,     ///< testing: agent actions, lane changes restricted for safety
  rule_based,  ///< baseline: AVs keep SUMO's LC2013 with their ramp in the route from the start
  /// The reference code's baseline: AVs keep LC2013 (mode 1617) on the through route and
  /// reach their ramp only when the reference router finds them in lane 0 of the edge
  /// before it, as under RL; LC2013 does not know their destination.
  rule_based_reference
};

/// True in the modes where SUMO's LC2013, not the agent, steers the AVs.
constexpr bool sumo_steers_avs(ControlMode m) {
  return m == ControlMode::rule_based || m == ControlMode::rule_based_reference;
}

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
  v.integer("lane_change_window", c.lane_change_window, IntRange{0, 1'000'000});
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

/// A SUMO option a configuration may not give in sumo_options, and why.
struct RefusedSumoOption {
  std::string_view name;
  std::string_view why;
};

/// The options grl sets itself (in ramp.sumocfg or at every load) and those that make SUMO
/// wait, stop or count differently from what grl reads. SUMO's short names and synonyms too.
inline constexpr std::array<RefusedSumoOption, 38> refused_sumo_options{{
    {"-c", "grl loads its own generated ramp.sumocfg"},
    {"--configuration-file", "grl loads its own generated ramp.sumocfg"},
    {"-n", "grl generates the network from the scenario's geometry keys"},
    {"--net-file", "grl generates the network from the scenario's geometry keys"},
    {"--net", "grl generates the network from the scenario's geometry keys"},
    {"-r", "grl generates the routes from the scenario's speeds and inflows"},
    {"--route-files", "grl generates the routes from the scenario's speeds and inflows"},
    {"--routes", "grl generates the routes from the scenario's speeds and inflows"},
    {"-b", "grl starts every episode at time 0"},
    {"--begin", "grl starts every episode at time 0"},
    {"-e", "an episode ends by scenario.horizon; SUMO ending first would fail the run"},
    {"--end", "an episode ends by scenario.horizon; SUMO ending first would fail the run"},
    {"--step-length", "grl sets it from scenario.step_length"},
    {"--seed", "grl seeds every episode from the run's seed (--seed)"},
    {"--random", "grl seeds every episode from the run's seed (--seed)"},
    {"-X", "grl loads with --xml-validation never"},
    {"--xml-validation", "grl loads with --xml-validation never"},
    {"--collision.action", "grl counts collisions with collision.action warn"},
    {"--collision.check-junctions", "grl counts collisions with junction checks on"},
    {"--time-to-teleport", "grl disables teleports (a teleported vehicle would leave its slot)"},
    {"--no-step-log", "grl sets it in ramp.sumocfg"},
    {"-W", "grl sets it in ramp.sumocfg"},
    {"--no-warnings", "grl sets it in ramp.sumocfg"},
    {"--duration-log.disable", "grl sets it in ramp.sumocfg"},
    {"--remote-port", "SUMO would wait for a TraCI client and the run hang"},
    {"--num-clients", "SUMO would wait for more TraCI clients and the run hang"},
    {"-C", "SUMO would save its configuration and exit instead of simulating"},
    {"--save-configuration", "SUMO would save its configuration and exit instead of simulating"},
    {"--save-template", "SUMO would save a template and exit instead of simulating"},
    {"--save-schema", "SUMO would save its schema and exit instead of simulating"},
    {"-?", "SUMO would print its help and exit instead of simulating"},
    {"--help", "SUMO would print its help and exit instead of simulating"},
    {"-V", "SUMO would print its version and exit instead of simulating"},
    {"--version", "SUMO would print its version and exit instead of simulating"},
    {"-S", "grl starts sumo-gui with --start"},
    {"--start", "grl starts sumo-gui with --start"},
    {"-Q", "grl starts sumo-gui with --quit-on-end"},
    {"--quit-on-end", "grl starts sumo-gui with --quit-on-end"},
}};

/// Why `option` (one element of sumo_options; "--name=value" counts as "--name") may not be
/// given, or "" when it may.
inline std::string_view refused_sumo_option(std::string_view option) {
  const std::string_view name = option.substr(0, option.find('='));
  for (const auto& r : refused_sumo_options)
    if (r.name == name) return r.why;
  return {};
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
