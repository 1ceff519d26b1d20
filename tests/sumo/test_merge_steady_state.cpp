// No heap allocation per merge step in steady state, measured with a counting operator new
// around each phase of env.step: our code (actions, state, tensors, reward) versus libsumo's step.
#include "merge_test_support.hpp"
#include "steady_state_allocations.hpp"

#include <grl/sumo/merge/libsumo.hpp>

#include <doctest/doctest.h>

using MergeEnv = grl::sumo::DefaultMergeEnvironment;

TEST_CASE("merge steady-state steps: our phases allocate nothing, libsumo's step is measured apart") {
  MergeEnv env(grl_test::merge_config("merge_steady_state", grl::sumo::MergeDensity::medium));
  grl_test::MergeRandomActions actions(6);
  env.reset(8);
  // All-keep actions on even steps give steps without any command.
  const grl_test::StepAllocations n = grl_test::count_step_allocations(env, MergeEnv::actions_type::Zero().eval(), actions);
  MESSAGE(n.describe());
  CHECK(n.steady > 300);
  CHECK(n.commanded_steps > 50);
  CHECK(n.ours == 0);
}
