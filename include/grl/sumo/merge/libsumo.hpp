#pragma once
// The on-ramp merge on libsumo, in this process: MergeEnvironment<Sizes> (environment.hpp).

#include <grl/sumo/libsumo_backend.hpp>
#include <grl/sumo/merge/environment.hpp>

namespace grl::sumo {

/// 48 main-road and 16 ramp vehicles, 2 main lanes: N = 64, F = 8, A = 5.
using DefaultMergeEnvironment = MergeEnvironment<>;
static_assert(GraphEnvironment<DefaultMergeEnvironment>, "MergeEnvironment must satisfy grl::GraphEnvironment");

}  // namespace grl::sumo
