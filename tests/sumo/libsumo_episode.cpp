// The libsumo side of the back-end comparison (test_traci_backend.cpp).
#include "backend_episode.hpp"

#include <grl/sumo/ramp/libsumo.hpp>

namespace grl_test {

EpisodeRecord libsumo_episode(const grl::sumo::RampScenarioConfig& config, std::uint64_t seed, std::uint32_t action_seed) {
  grl::sumo::PaperRampEnvironment env(config);
  return record_episode(env, seed, action_seed);
}

}  // namespace grl_test
