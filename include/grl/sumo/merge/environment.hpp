#pragma once
// The on-ramp merge (scenario.hpp) as a GraphEnvironment through the environment template,
// with the merge's geometry accessors. The back end is a template parameter; this header
// includes no SUMO header: include <grl/sumo/merge/libsumo.hpp> (libsumo) or
// <grl/sumo/merge/traci.hpp> (TraCI).

#include <grl/env/environment.hpp>
#include <grl/sumo/merge/scenario.hpp>
#include <grl/sumo/scenario_environment.hpp>

#include <utility>

namespace grl::sumo {

/// SUMO's on-ramp merge as a graph environment (satisfies grl::GraphEnvironment).
///
/// Slots: the k-th vehicle to depart (either road, either type) is slot k for the whole
/// episode; mask 1 marks an AV on the road. Actions per AV slot: 0 keep, 1 left, 2 right,
/// 3 faster, 4 slower (MergeModel). A back end drives one simulation per process:
/// constructing a second environment on it while one lives throws.
///
/// @tparam Sizes    MergeSizes<...>: vehicle counts and main lanes (compile time)
/// @tparam Backend  Libsumo (in-process, the default) or Traci (a sumo / sumo-gui process)
template <class Sizes = DefaultMergeSizes, class Backend = Libsumo>
class MergeEnvironment : public ScenarioEnvironment<MergeScenario<Sizes>, Backend> {
  using base = ScenarioEnvironment<MergeScenario<Sizes>, Backend>;

 public:
  using sizes_type = Sizes;
  static constexpr int num_main = Sizes::num_main;
  static constexpr int num_ramp = Sizes::num_ramp;
  static constexpr int num_main_lanes = Sizes::num_main_lanes;

  explicit MergeEnvironment(MergeScenarioConfig config = {}, SimulatorOptions simulator = {})
      : base(std::move(config), simulator) {}

  /// Commands (lane changes and target speeds) the last apply_actions() sent to SUMO.
  int commands_sent() const { return this->model().commands_sent(); }
  /// Distance along the main road at which the acceleration lane starts (m; known after reset).
  double acceleration_lane_start() const { return this->model().geometry().acc_start; }
  /// Distance along the main road at which the acceleration lane ends (m).
  double acceleration_lane_end() const { return this->model().geometry().acc_end; }
  /// Length of the main road as SUMO built it, in's start to out's end (m).
  double road_length() const { return this->model().geometry().road_length; }
  /// The built network's offsets (MergeGeometry).
  const MergeGeometry& geometry() const { return this->model().geometry(); }
};

}  // namespace grl::sumo
