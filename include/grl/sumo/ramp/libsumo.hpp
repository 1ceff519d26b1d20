#pragma once
// The ramp scenario on libsumo, in this process: RampEnvironment<Sizes> (environment.hpp).

#include <grl/sumo/libsumo_backend.hpp>
#include <grl/sumo/ramp/environment.hpp>

namespace grl::sumo {

/// The paper's scenario: 20 HVs, 20 AVs, 3 lanes, F = 8.
using PaperRampEnvironment = RampEnvironment<PaperRampSizes>;
static_assert(GraphEnvironment<PaperRampEnvironment>, "RampEnvironment must satisfy grl::GraphEnvironment");

}  // namespace grl::sumo
