#pragma once
// Compile-time sizes of the on-ramp merge: vehicles per episode on each road, main lanes and
// the feature width they imply. Run-time values live in MergeScenarioConfig (config.hpp).

namespace grl::sumo {

/// Sizes of the on-ramp merge.
///
/// @tparam NumMain    vehicles per episode on the main road (HVs and AVs)
/// @tparam NumRamp    vehicles per episode on the on-ramp
/// @tparam MainLanes  main-road lanes (lane 0 the rightmost; the acceleration lane joins it)
template <int NumMain = 48, int NumRamp = 16, int MainLanes = 2>
struct MergeSizes {
  static_assert(NumMain > 0, "MergeSizes: NumMain must be positive");
  static_assert(NumRamp > 0, "MergeSizes: NumRamp must be positive");
  static_assert(MainLanes >= 1 && MainLanes <= 8, "MergeSizes: MainLanes must be in [1, 8]");

  static constexpr int num_main = NumMain;
  static constexpr int num_ramp = NumRamp;
  /// Slot k is the k-th vehicle to depart, on either road, of either type.
  static constexpr int num_nodes = NumMain + NumRamp;
  static constexpr int num_main_lanes = MainLanes;
  /// Lane one-hot: the acceleration lane (or the ramp) and each main lane.
  static constexpr int num_lane_features = MainLanes + 1;
  /// [speed, x, lane one-hot, from_ramp, to_merge_end, is_av].
  static constexpr int num_features = 2 + num_lane_features + 3;
};

/// 48 main-road and 16 ramp vehicles on 2 main lanes: N = 64, F = 8.
using DefaultMergeSizes = MergeSizes<>;
static_assert(DefaultMergeSizes::num_nodes == 64 && DefaultMergeSizes::num_features == 8);

}  // namespace grl::sumo
