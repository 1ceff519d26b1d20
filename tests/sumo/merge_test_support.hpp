#pragma once
// Shared set-up of the real-SUMO merge tests: a configuration whose files go to a per-test
// directory of the process's own, deterministic random actions, and one episode recorded for
// comparing the two back ends. Back-end neutral (it includes no SUMO header): a test unit
// includes <grl/sumo/merge/libsumo.hpp> or <grl/sumo/merge/traci.hpp> itself.

#include "scratch_dir.hpp"

#include <grl/sumo/merge/environment.hpp>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace grl_test {

using MergeActions = grl::ActionVector<grl::sumo::DefaultMergeSizes::num_nodes>;

/// The default merge at `density` with its files in <process scratch>/<name>.
inline grl::sumo::MergeScenarioConfig merge_config(const std::string& name, grl::sumo::MergeDensity density,
                                                   grl::sumo::ControlMode mode = grl::sumo::ControlMode::rl) {
  grl::sumo::MergeScenarioConfig c;
  c.work_dir = scratch_path(name).string();
  c.density = density;
  c.mode = mode;
  return c;
}

/// Uniform random actions in {0, ..., 4} for every slot (slots with mask 0 are ignored).
struct MergeRandomActions {
  explicit MergeRandomActions(std::uint32_t seed) : rng(seed) {}
  const MergeActions& next() {
    for (int i = 0; i < MergeActions::RowsAtCompileTime; ++i) actions(i) = static_cast<std::int32_t>(rng() % 5);
    return actions;
  }
  std::mt19937 rng;
  MergeActions actions = MergeActions::Zero();
};

/// What one episode produced, step by step: every step's reward, reward split, features,
/// adjacency and mask, then the final metrics (for comparing two runs or two back ends).
struct MergeEpisodeTrace {
  std::vector<double> steps;
  grl::sumo::MergeMetrics metrics;
};

/// Resets `env` with `seed` and steps it with MergeRandomActions(action_seed) to the episode's end.
template <class Env>
MergeEpisodeTrace record_merge_episode(Env& env, std::uint64_t seed, std::uint32_t action_seed) {
  MergeEpisodeTrace t;
  MergeRandomActions actions(action_seed);
  env.reset(seed);
  for (;;) {
    const grl::StepResult r = env.step(actions.next());
    const auto& o = env.observation();
    t.steps.push_back(r.reward);
    t.steps.insert(t.steps.end(), env.agent_rewards().data(), env.agent_rewards().data() + env.agent_rewards().size());
    t.steps.insert(t.steps.end(), o.features.data(), o.features.data() + o.features.size());
    t.steps.insert(t.steps.end(), o.adjacency.data(), o.adjacency.data() + o.adjacency.size());
    t.steps.insert(t.steps.end(), o.mask.data(), o.mask.data() + o.mask.size());
    if (r.done || r.truncated) break;
  }
  t.metrics = env.metrics();
  return t;
}

MergeEpisodeTrace libsumo_merge_episode(const grl::sumo::MergeScenarioConfig& config, std::uint64_t seed,
                                        std::uint32_t action_seed);
MergeEpisodeTrace traci_merge_episode(const grl::sumo::MergeScenarioConfig& config, std::uint64_t seed,
                                      std::uint32_t action_seed);

}  // namespace grl_test
