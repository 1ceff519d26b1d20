// The merge through TraCI (sumo as a child process) and through libsumo: the same episode,
// step for step, under the agent (rl_safe, random actions) and under the rule baseline.
#include "merge_test_support.hpp"

#include <doctest/doctest.h>

using grl::sumo::ControlMode;
using grl::sumo::MergeDensity;

namespace {

void check_same(ControlMode mode, const char* name) {
  const auto config = grl_test::merge_config(name, MergeDensity::hard, mode);
  const grl_test::MergeEpisodeTrace a = grl_test::libsumo_merge_episode(config, 7, 3);
  const grl_test::MergeEpisodeTrace b = grl_test::traci_merge_episode(config, 7, 3);
  CHECK(a.steps.size() == b.steps.size());
  CHECK(a.steps == b.steps);
  CHECK(a.metrics.steps == b.metrics.steps);
  CHECK(a.metrics.merges == b.metrics.merges);
  CHECK(a.metrics.emergency_brakes == b.metrics.emergency_brakes);
  CHECK(a.metrics.ramp_delay_s() == b.metrics.ramp_delay_s());
  CHECK(a.metrics.commands_blocked == b.metrics.commands_blocked);
  CHECK(a.metrics.merges > 0);
}

}  // namespace

TEST_CASE("merge: TraCI and libsumo give the same rl_safe episode (random actions)") {
  check_same(ControlMode::rl_safe, "merge_traci_rl_safe");
}

TEST_CASE("merge: TraCI and libsumo give the same rule-based episode") {
  check_same(ControlMode::rule_based, "merge_traci_rule");
}
