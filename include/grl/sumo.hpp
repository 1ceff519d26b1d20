#pragma once
// Umbrella header of grl's SUMO scenarios on libsumo (link grl::sumo): the ramp (the paper's)
// and the on-ramp merge, each a Scenario of the environment template.

#include <grl/grl.hpp>

#include <grl/sumo/merge/libsumo.hpp>
#include <grl/sumo/ramp/libsumo.hpp>
