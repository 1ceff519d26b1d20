// The TraCI side of the back-end comparison (test_traci_backend.cpp): plain sumo as a child.
#include "backend_episode.hpp"

#include <grl/sumo/ramp/traci.hpp>
#include <grl/sumo/switched_backend.hpp>

namespace grl_test {

EpisodeRecord traci_episode(const grl::sumo::RampScenarioConfig& config, std::uint64_t seed, std::uint32_t action_seed) {
  grl::sumo::TraciRampEnvironment<> env(config);
  return record_episode(env, seed, action_seed);
}

const grl::sumo::SwitchedCalls& traci_calls() { return grl::sumo::calls_of<grl::sumo::Traci>(); }

}  // namespace grl_test
