#pragma once
// Umbrella header of grl's core (Eigen only). The libsumo adapter is <grl/sumo.hpp>.

#include <grl/version.hpp>

#include <grl/core/fields.hpp>
#include <grl/core/rng.hpp>
#include <grl/graph/observation.hpp>
#include <grl/env/environment.hpp>
#include <grl/io/metrics_log.hpp>
#include <grl/graph/batch.hpp>
#include <grl/nn/network.hpp>
#include <grl/nn/graph_attention.hpp>
#include <grl/nn/graph_sage.hpp>
#include <grl/nn/optimizer.hpp>
#include <grl/nn/parameters.hpp>
#include <grl/rl/q_network.hpp>
#include <grl/rl/agents.hpp>
#include <grl/rl/episode.hpp>
#include <grl/replay/replay_buffer.hpp>
#include <grl/replay/sum_tree.hpp>
#include <grl/replay/prioritized.hpp>
#include <grl/replay/persist.hpp>
#include <grl/rl/replay_policy.hpp>
#include <grl/io/checkpoint.hpp>
#include <grl/io/files.hpp>
#include <grl/io/hash.hpp>
#include <grl/io/npz.hpp>
#include <grl/rl/agent_checkpoint.hpp>
#include <grl/env/leader_lane_env.hpp>
