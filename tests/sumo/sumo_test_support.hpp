#pragma once
// Shared set-up of the real-SUMO tests: a per-test work directory of the process's own and a
// deterministic random action source.

#include "scratch_dir.hpp"

#include <grl/sumo.hpp>

#include <cstdint>
#include <random>
#include <string>

namespace grl_test {

using Env = grl::sumo::PaperRampEnvironment;

/// Paper preset with its files in <process scratch>/<name>: the same directory for the same
/// name within a process (so the netconvert cache is seen again), never another process's.
inline grl::sumo::RampScenarioConfig sumo_config(const std::string& name,
                                                 grl::sumo::ControlMode mode = grl::sumo::ControlMode::rl) {
  grl::sumo::RampScenarioConfig c = grl::sumo::paper_preset();
  c.work_dir = scratch_path(name).string();
  c.mode = mode;
  return c;
}

/// Uniform random actions in {0, 1, 2} for every slot (slots with mask 0 are ignored).
struct RandomActions {
  explicit RandomActions(std::uint32_t seed) : rng(seed) {}
  const Env::actions_type& next() {
    for (int i = 0; i < Env::num_nodes; ++i) actions(i) = static_cast<std::int32_t>(rng() % 3);
    return actions;
  }
  std::mt19937 rng;
  Env::actions_type actions = Env::actions_type::Ones();
};

}  // namespace grl_test
