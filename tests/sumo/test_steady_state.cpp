// No heap allocation per step in steady state, measured with a counting operator new around
// each phase of env.step: our code (actions, state, tensors, reward) versus libsumo's step.
#include "steady_state_allocations.hpp"
#include "sumo_test_support.hpp"

#include <doctest/doctest.h>

using grl_test::Env;

TEST_CASE("steady-state steps: our phases allocate nothing, libsumo's step is measured apart") {
  Env env(grl_test::sumo_config("steady_state"));
  grl_test::RandomActions actions(6);
  env.reset(8);
  // Straight-only actions on even steps give steps without any lane-change command.
  const grl_test::StepAllocations n = grl_test::count_step_allocations(env, Env::actions_type::Ones().eval(), actions);
  MESSAGE(n.describe());
  CHECK(n.steady > 300);
  CHECK(n.commanded_steps > 50);
  CHECK(n.ours == 0);
}
