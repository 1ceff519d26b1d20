#pragma once
// The ramp scenario through TraCI: SUMO (or sumo-gui) in a child process, the same adapter
// code as the libsumo one. A translation unit including this one cannot use libsumo.

#include <grl/sumo/ramp/environment.hpp>
#include <grl/sumo/traci_backend.hpp>

namespace grl::sumo {

/// RampEnvironment over TraCI; `SimulatorOptions{.gui = true}` shows it in sumo-gui.
template <class Sizes = PaperRampSizes>
using TraciRampEnvironment = RampEnvironment<Sizes, Traci>;
static_assert(GraphEnvironment<TraciRampEnvironment<>>, "the TraCI RampEnvironment must satisfy grl::GraphEnvironment");

}  // namespace grl::sumo
