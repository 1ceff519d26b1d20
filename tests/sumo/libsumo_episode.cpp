// The libsumo side of the back-end comparison (test_traci_backend.cpp).
#include "backend_episode.hpp"

#include <grl/sumo/ramp/libsumo.hpp>
#include <grl/sumo/switched_backend.hpp>

namespace grl_test {

EpisodeRecord libsumo_episode(const grl::sumo::RampScenarioConfig& config, std::uint64_t seed, std::uint32_t action_seed) {
  grl::sumo::PaperRampEnvironment env(config);
  return record_episode(env, seed, action_seed);
}

EpisodeRecord switched_episode(const grl::sumo::RampScenarioConfig& config, std::uint64_t seed, std::uint32_t action_seed,
                               bool gui) {
  grl::sumo::RampEnvironment<grl::sumo::PaperRampSizes, grl::sumo::Switched> env(config, {.gui = gui});
  return record_episode(env, seed, action_seed);
}

const grl::sumo::SwitchedCalls& libsumo_calls() { return grl::sumo::calls_of<grl::sumo::Libsumo>(); }

}  // namespace grl_test
