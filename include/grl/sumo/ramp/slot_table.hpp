#pragma once
// Per-slot vehicle state of the ramp scenario, filled from libsumo once per step and read by
// the observation builder and the reward. Plain arrays: building tensors and rewards from it
// needs no simulator, which is how the tests check them on constructed situations.

#include <grl/sumo/ramp/sizes.hpp>
#include <grl/sumo/slots.hpp>

#include <array>
#include <cstdint>

namespace grl::sumo {

/// State of every node slot (HV k in slot k, AV k in slot num_hv + k, k in departure order).
template <class Sizes>
struct SlotTable {
  static constexpr int size = Sizes::num_nodes;

  std::array<SlotStatus, size> status{};
  /// -1 for an HV, else the AV's ramp r (its intention is 1 + r).
  std::array<std::int8_t, size> ramp{};
  std::array<double, size> speed{};  ///< m/s
  std::array<double, size> x{};      ///< m along the highway from its start
  /// Lane on the last normal edge (0 = rightmost); kept while inside a junction.
  std::array<std::int8_t, size> lane{};
  /// Highway edge index while on a normal highway edge, -1 inside a junction.
  std::array<std::int8_t, size> segment{};
  /// This step: the lane changed (between two normal edges' lanes).
  std::array<bool, size> lane_changed{};
  /// This step: the lane changed back (metrics.hpp's LaneChangeHistory: a reversal).
  std::array<bool, size> lane_change_reversed{};
  /// This step: the lane changed within the penalty window of the previous change.
  std::array<bool, size> lane_change_penalised{};
  /// This step: the vehicle began braking harder than emergency_brake_decel (an emergency brake).
  std::array<bool, size> hard_brake{};
  /// This step: the vehicle entered a collision (P_C counts these).
  std::array<bool, size> collided{};
  /// This step: +1 the AV took its own off-ramp, -1 it left the highway anywhere else, 0 neither.
  std::array<std::int8_t, size> exit_event{};
  /// This step's lane-change command of an AV slot.
  std::array<CommandStatus, size> command{};

  static constexpr bool is_av(int slot) { return slot >= Sizes::num_hv; }
  bool present(int slot) const { return status[static_cast<std::size_t>(slot)] == SlotStatus::on_road; }

  void clear() { *this = SlotTable{}; }
};

}  // namespace grl::sumo
