// The libsumo side of the merge's back-end comparison (test_merge_traci.cpp).
#include "merge_test_support.hpp"

#include <grl/sumo/merge/libsumo.hpp>

namespace grl_test {

MergeEpisodeTrace libsumo_merge_episode(const grl::sumo::MergeScenarioConfig& config, std::uint64_t seed,
                                        std::uint32_t action_seed) {
  grl::sumo::DefaultMergeEnvironment env(config);
  return record_merge_episode(env, seed, action_seed);
}

}  // namespace grl_test
