#pragma once
// Shared set-up of the real-SUMO merge tests: a configuration whose files go to a per-test
// directory of the process's own, and deterministic action sources.

#include "scratch_dir.hpp"

#include <grl/sumo/merge/libsumo.hpp>

#include <cstdint>
#include <random>
#include <string>

namespace grl_test {

using MergeEnv = grl::sumo::DefaultMergeEnvironment;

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
  const MergeEnv::actions_type& next() {
    for (int i = 0; i < MergeEnv::num_nodes; ++i) actions(i) = static_cast<std::int32_t>(rng() % 5);
    return actions;
  }
  std::mt19937 rng;
  MergeEnv::actions_type actions = MergeEnv::actions_type::Zero();
};

}  // namespace grl_test
