#pragma once
// SUMO's lane-change bits that the scenarios use: the mode under RL and the state bits of a
// blocked change (the rl_safe filter).

#include <string>

namespace grl::sumo::detail {

/// Lane-change mode under RL: only TraCI requests move the AV, respecting safe gaps.
inline constexpr int lane_change_mode_rl = 512;

// SUMO's LaneChangeAction bits (tools/traci/constants.py); libsumo's headers lack them.
inline constexpr int lca_unknown = 1 << 30;
inline constexpr int lca_blocked = (1 << 9) | (1 << 10) | (1 << 11) | (1 << 12) | (1 << 14) | (1 << 28);

/// True when SUMO reports the change of `id` in direction `dir` (+1 left, -1 right) blocked
/// or cannot tell (Backend::Vehicle::getLaneChangeState).
template <class Backend>
bool lane_change_blocked(const std::string& id, int dir) {
  const int state = Backend::Vehicle::getLaneChangeState(id, dir).first;
  return (state & (lca_unknown | lca_blocked)) != 0;
}

}  // namespace grl::sumo::detail
