#pragma once
// Per-slot vehicle state of the on-ramp merge, filled from SUMO once per step and read by the
// observation builder and the reward. Plain arrays: building tensors and rewards from it needs
// no simulator, which is how the tests check them on constructed situations.

#include <grl/sumo/merge/sizes.hpp>
#include <grl/sumo/slots.hpp>

#include <array>
#include <cstddef>
#include <cstdint>

namespace grl::sumo {

/// Where the built network put the merge, as distances X along the main road from in's start
/// (read from SUMO: junctions take a few metres of the configured lengths).
struct MergeGeometry {
  double acc_start = 0.0;    ///< the acceleration lane (acc) starts here
  double acc_end = 0.0;      ///< and ends here
  double out_start = 0.0;    ///< out starts here
  double road_length = 0.0;  ///< out ends here
  double acc_length() const { return acc_end - acc_start; }
};

/// State of every node slot: slot k holds the k-th vehicle to depart, for the whole episode.
template <class Sizes>
struct MergeSlotTable {
  static constexpr int size = Sizes::num_nodes;
  /// lane[] value of the acceleration lane (and of the ramp before it); main lane i is 1 + i.
  static constexpr std::int8_t acceleration_lane = 0;

  std::array<SlotStatus, size> status{};
  std::array<bool, size> av{};
  std::array<bool, size> from_ramp{};  ///< departed on the ramp (merged or not)
  std::array<double, size> speed{};    ///< m/s
  /// m along the main road; a ramp vehicle's X reaches acc's start where its ramp and junction lane end.
  std::array<double, size> x{};
  /// The lane one-hot's index: 0 on the ramp or the acceleration lane, 1 + i on main lane i
  /// (0 the rightmost); inside a junction the last normal edge's.
  std::array<std::int8_t, size> lane{};
  /// SUMO's lane index on the current normal edge, and that edge's lanes; 0 lanes inside a
  /// junction (where no action is sent).
  std::array<std::int8_t, size> edge_lane{};
  std::array<std::int8_t, size> edge_lanes{};
  /// This step: the lane changed (between two normal edges' lanes).
  std::array<bool, size> lane_changed{};
  /// This step: the lane changed back (metrics.hpp's LaneChangeHistory: a reversal).
  std::array<bool, size> lane_change_reversed{};
  /// This step: a ramp vehicle reached a main lane.
  std::array<bool, size> merged{};
  /// This step: the vehicle entered a collision.
  std::array<bool, size> collided{};
  /// This step: the vehicle started braking harder than emergency_brake_decel.
  std::array<bool, size> hard_brake{};
  /// This step's command of an AV slot.
  std::array<CommandStatus, size> command{};
  /// A faster / slower target speed is in force (SUMO holds it until it is released).
  std::array<bool, size> speed_set{};

  bool present(int slot) const { return status[static_cast<std::size_t>(slot)] == SlotStatus::on_road; }
  bool present_av(int slot) const { return present(slot) && av[static_cast<std::size_t>(slot)]; }
  bool on_acceleration_lane(int slot) const { return lane[static_cast<std::size_t>(slot)] == acceleration_lane; }

  void clear() { *this = MergeSlotTable{}; }
};

}  // namespace grl::sumo
