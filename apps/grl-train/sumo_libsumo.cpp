// sumo_backends.hpp: libsumo's call table (SUMO in this process).
#include <grl/sumo/libsumo_backend.hpp>

#include "sumo_backends.hpp"

const grl::sumo::SwitchedCalls& grl::train::libsumo_calls() { return sumo::calls_of<sumo::Libsumo>(); }
