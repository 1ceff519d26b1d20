// sumo_backends.hpp: libtraci's call table (a sumo-gui child process over TraCI). Its header
// comes first: it selects the API that every SUMO header of this unit declares.
#include <grl/sumo/traci_backend.hpp>

#include "sumo_backends.hpp"

const grl::sumo::SwitchedCalls& grl::train::traci_calls() { return sumo::calls_of<sumo::Traci>(); }
