#pragma once
// Umbrella header of grl's libsumo adapter (link grl::sumo).

#include <grl/grl.hpp>

#include <grl/sumo/ramp_env.hpp>
