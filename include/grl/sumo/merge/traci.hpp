#pragma once
// The on-ramp merge through TraCI: SUMO (or sumo-gui) in a child process, the same adapter
// code as the libsumo one. A translation unit including this one cannot use libsumo.

#include <grl/sumo/merge/environment.hpp>
#include <grl/sumo/traci_backend.hpp>

namespace grl::sumo {

/// MergeEnvironment over TraCI; `SimulatorOptions{.gui = true}` shows it in sumo-gui.
template <class Sizes = DefaultMergeSizes>
using TraciMergeEnvironment = MergeEnvironment<Sizes, Traci>;
static_assert(GraphEnvironment<TraciMergeEnvironment<>>, "the TraCI MergeEnvironment must satisfy grl::GraphEnvironment");

}  // namespace grl::sumo
