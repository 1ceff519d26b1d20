#pragma once
// Who steers the AVs of a scenario in a phase: the agent (with or without the safety filter)
// or SUMO's own lane-change model (a rule-based baseline).

#include <cstdint>

namespace grl::sumo {

enum class ControlMode : std::uint8_t {
  rl,          ///< training: AV commands come from the agent (lane-change mode 512)
  rl_safe,     ///< testing: agent actions, lane changes SUMO reports blocked are dropped
  rule_based,  ///< baseline: SUMO's LC2013 steers the AVs (each scenario says how it routes them)
  /// The ramp's reference-code baseline: AVs keep LC2013 (mode 1617) on the through route and
  /// reach their ramp only when the reference router finds them in lane 0 of the edge
  /// before it, as under RL; LC2013 does not know their destination.
  rule_based_reference
};

/// True in the modes where SUMO's LC2013, not the agent, steers the AVs.
constexpr bool sumo_steers_avs(ControlMode m) {
  return m == ControlMode::rule_based || m == ControlMode::rule_based_reference;
}

}  // namespace grl::sumo
