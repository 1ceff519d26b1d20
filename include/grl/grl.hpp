#pragma once
// Umbrella header of grl's core (Eigen only). The libsumo adapter is <grl/sumo.hpp>.

#include <grl/version.hpp>

#include <grl/graph/observation.hpp>
#include <grl/env/environment.hpp>
#include <grl/io/metrics_log.hpp>
#include <grl/graph/batch.hpp>
#include <grl/nn/network.hpp>
#include <grl/nn/optimizer.hpp>
#include <grl/nn/parameters.hpp>
#include <grl/rl/q_network.hpp>
