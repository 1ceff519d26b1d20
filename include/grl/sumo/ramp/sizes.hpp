#pragma once
// Compile-time sizes of the ramp scenario: vehicle counts, lanes and the feature width they
// imply. Run-time values live in RampScenarioConfig (config.hpp).

namespace grl::sumo {

/// Sizes of the two-off-ramp highway scenario.
///
/// @tparam NumHV         human-driven vehicles per episode (slots 0 .. NumHV-1)
/// @tparam NumAVPerRamp  automated vehicles bound for each of the two off-ramps
/// @tparam Lanes         highway lanes (lane 0 is the rightmost, the only one leading to a ramp)
template <int NumHV = 20, int NumAVPerRamp = 10, int Lanes = 3>
struct RampSizes {
  static_assert(NumHV >= 0, "RampSizes: NumHV must not be negative");
  static_assert(NumAVPerRamp > 0, "RampSizes: NumAVPerRamp must be positive");
  static_assert(Lanes >= 2, "RampSizes: the highway needs at least 2 lanes");

  static constexpr int num_hv = NumHV;
  static constexpr int num_ramps = 2;  // RampScenarioConfig::ramp_positions has two entries
  static constexpr int num_av_per_ramp = NumAVPerRamp;
  static constexpr int num_av = NumAVPerRamp * num_ramps;
  static constexpr int num_nodes = num_hv + num_av;
  static constexpr int num_lanes = Lanes;
  static constexpr int num_highway_edges = num_ramps + 1;  // highway_0 .. highway_<num_ramps>
  /// Intention one-hot: 0 = HV (drives through), 1 + r = AV bound for ramp r.
  static constexpr int num_intentions = 1 + num_ramps;
  /// [V/Vmax, X/L, lane one-hot, intention one-hot].
  static constexpr int num_features = 2 + num_lanes + num_intentions;
};

/// The paper's sizes: 20 HVs, 20 AVs (10 per ramp), 3 lanes, F = 8.
using PaperRampSizes = RampSizes<20, 10, 3>;
static_assert(PaperRampSizes::num_nodes == 40 && PaperRampSizes::num_features == 8);

}  // namespace grl::sumo
