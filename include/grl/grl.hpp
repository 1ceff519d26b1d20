#pragma once
// Umbrella header of grl's core (Eigen only). The libsumo adapter is <grl/sumo.hpp>.

#include <grl/version.hpp>

#include <grl/graph/observation.hpp>
#include <grl/env/environment.hpp>
#include <grl/io/metrics_log.hpp>
