// No heap allocation per merge step in steady state, measured with a counting operator new
// around each phase of env.step: our code (actions, state, tensors, reward) versus libsumo's step.
#include "alloc_counter.hpp"
#include "merge_test_support.hpp"

#include <grl/sumo/merge/libsumo.hpp>

#include <doctest/doctest.h>

using MergeEnv = grl::sumo::DefaultMergeEnvironment;

TEST_CASE("merge steady-state steps: our phases allocate nothing, libsumo's step is measured apart") {
  MergeEnv env(grl_test::merge_config("merge_steady_state", grl::sumo::MergeDensity::medium));
  grl_test::MergeRandomActions actions(6);
  env.reset(8);
  const MergeEnv::actions_type keep = MergeEnv::actions_type::Zero();
  long steady = 0, ours = 0, commanded_steps = 0, command_allocs = 0, sumo_allocs = 0, event_steps = 0,
       event_allocs = 0, commands = 0;
  bool prev_events = true;
  for (;;) {
    // All-keep actions on even steps give steps without any command.
    const auto& a = (env.simulation_step() % 2 == 0) ? keep : actions.next();
    const long a0 = grl_test::allocations();
    env.apply_actions(a);
    const long a1 = grl_test::allocations();
    env.advance_simulation();
    const long a2 = grl_test::allocations();
    const grl::StepResult r = env.finish_step();
    const long a3 = grl_test::allocations();
    const bool events = env.last_events().any();
    if (!events && !prev_events) {
      ++steady;
      sumo_allocs += a2 - a1;
      if (env.commands_sent() == 0) {
        ours += (a1 - a0) + (a3 - a2);
      } else {
        ++commanded_steps;
        commands += env.commands_sent();
        command_allocs += a1 - a0;
        ours += a3 - a2;
      }
    } else {
      ++event_steps;
      event_allocs += (a1 - a0) + (a3 - a2);
    }
    prev_events = events;
    if (r.done || r.truncated) break;
  }
  MESSAGE("steady steps " << steady << ": our phases " << ours << " allocations; libsumo step "
          << static_cast<double>(sumo_allocs) / static_cast<double>(steady) << " per step; commands "
          << static_cast<double>(command_allocs) / static_cast<double>(commands) << " per command ("
          << commands << " commands in " << commanded_steps << " steps); event steps " << event_steps
          << " with " << event_allocs << " allocations in our phases");
  CHECK(steady > 300);
  CHECK(commanded_steps > 50);
  CHECK(ours == 0);
}
