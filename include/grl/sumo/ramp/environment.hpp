#pragma once
// The SUMO adapter of the paper's scenario: the two-off-ramp highway (scenario.hpp) as a
// GraphEnvironment through the environment template, with the ramp's geometry accessors.
// The back end is a template parameter; this header includes no SUMO header: include
// <grl/sumo/ramp/libsumo.hpp> (libsumo) or <grl/sumo/ramp/traci.hpp> (TraCI).

#include <grl/env/environment.hpp>
#include <grl/sumo/ramp/scenario.hpp>
#include <grl/sumo/scenario_environment.hpp>

#include <utility>

namespace grl::sumo {

/// SUMO's ramp scenario as a graph environment (satisfies grl::GraphEnvironment).
///
/// Slots: the k-th HV to depart is slot k, the k-th AV slot num_hv + k, for the whole episode.
/// Actions per AV slot: 0 = left (lane + 1), 1 = straight, 2 = right; clamped to the edge's
/// lanes, ignored inside junctions, ignored entirely by the rule-based mode. A back end drives
/// one simulation per process: constructing a second environment on it while one lives throws.
///
/// @tparam Sizes    RampSizes<...>: vehicle counts and lanes (compile time)
/// @tparam Backend  Libsumo (in-process, the default) or Traci (a sumo / sumo-gui process)
template <class Sizes = PaperRampSizes, class Backend = Libsumo>
class RampEnvironment : public ScenarioEnvironment<RampScenario<Sizes>, Backend> {
  using base = ScenarioEnvironment<RampScenario<Sizes>, Backend>;

 public:
  using sizes_type = Sizes;
  static constexpr int num_hv = Sizes::num_hv;
  static constexpr int num_av = Sizes::num_av;
  static constexpr int num_lanes = Sizes::num_lanes;
  static constexpr int num_highway_edges = Sizes::num_highway_edges;

  explicit RampEnvironment(RampScenarioConfig config = paper_preset(), SimulatorOptions simulator = {})
      : base(std::move(config), simulator) {}

  /// Lane-change commands the last apply_actions() sent to SUMO.
  int commands_sent() const { return this->model().commands_sent(); }
  /// Distance along the highway at which edge highway_k starts (m).
  double highway_edge_offset(int k) const { return this->model().highway_edge_offset(k); }
  /// Distance along the highway at which junction highway_j's internal lanes start (m).
  double junction_offset(int j) const { return this->model().junction_offset(j); }
  /// Length of the through road as SUMO built it (m).
  double road_length() const { return this->model().road_length(); }
};

}  // namespace grl::sumo
