#pragma once
// The two SUMO APIs grl-train's environments switch between (sumo::Switched): libsumo for
// training and --eval, libtraci for --eval --gui. Each table is made in a unit of its own
// (sumo_libsumo.cpp, sumo_traci.cpp), since SUMO's headers select one API per unit.

#include <grl/sumo/switched_backend.hpp>

namespace grl::train {

const sumo::SwitchedCalls& libsumo_calls();
const sumo::SwitchedCalls& traci_calls();

/// Hands both tables to sumo::Switched; main calls it before any environment exists.
inline void provide_sumo_backends() { sumo::Switched::provide(libsumo_calls(), &traci_calls()); }

}  // namespace grl::train
