#pragma once
// What every scenario's slot table says of a slot: whether a vehicle is in it, and what became
// of its AV's command in the last step.

#include <cstdint>

namespace grl::sumo {

enum class SlotStatus : std::uint8_t {
  empty,    ///< no vehicle has taken this slot yet
  on_road,  ///< on one of the scenario's roads (inside a junction too)
  left      ///< left the scenario's roads: never queried again
};

/// What became of an AV's action in a step.
enum class CommandStatus : std::uint8_t {
  none,     ///< no action counted: no AV, inside a junction, or SUMO steers the AVs
  kept,     ///< counted, no lane change to ask for (no lane change requested, or no lane beyond the road's edge)
  sent,     ///< the lane change went to SUMO
  dropped,  ///< the safety filter (rl_safe) held it back
  held      ///< too soon after the slot's previous lane change (the ramp's min_lane_change_interval)
};

}  // namespace grl::sumo
