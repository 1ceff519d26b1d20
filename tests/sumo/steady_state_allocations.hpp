#pragma once
// Heap allocations of each phase of env.step over one episode, with the counting operator new
// of alloc_counter.hpp (which the test's one source includes): our code (actions, state,
// tensors, reward) versus libsumo's step, in steady state (no event in this step or the last).

#include "alloc_counter.hpp"

#include <grl/env/environment.hpp>

#include <sstream>
#include <string>

namespace grl_test {

struct StepAllocations {
  long steady = 0;           ///< steady-state steps
  long ours = 0;             ///< allocations of our phases in them (commands excluded)
  long sumo = 0;             ///< allocations of libsumo's step in them
  long commanded_steps = 0;  ///< steady steps that sent commands
  long commands = 0;
  long command_allocs = 0;   ///< allocations of apply_actions in those steps (libsumo's command calls)
  long event_steps = 0;
  long event_allocs = 0;     ///< allocations of our phases in event steps

  std::string describe() const {
    std::ostringstream s;
    s << "steady steps " << steady << ": our phases " << ours << " allocations; libsumo step "
      << static_cast<double>(sumo) / static_cast<double>(steady) << " per step; commands "
      << static_cast<double>(command_allocs) / static_cast<double>(commands) << " per command (" << commands
      << " commands in " << commanded_steps << " steps); event steps " << event_steps << " with " << event_allocs
      << " allocations in our phases";
    return s.str();
  }
};

/// Runs `env`'s episode from its current state to its end: `quiet` (no commands) on even
/// simulation steps, `actions.next()` on odd ones.
template <class Env, class Actions>
StepAllocations count_step_allocations(Env& env, const typename Env::actions_type& quiet, Actions& actions) {
  StepAllocations n;
  bool prev_events = true;
  for (;;) {
    const auto& a = (env.simulation_step() % 2 == 0) ? quiet : actions.next();
    const long a0 = allocations();
    env.apply_actions(a);
    const long a1 = allocations();
    env.advance_simulation();
    const long a2 = allocations();
    const grl::StepResult r = env.finish_step();
    const long a3 = allocations();
    const bool events = env.last_events().any();
    if (!events && !prev_events) {
      ++n.steady;
      n.sumo += a2 - a1;
      if (env.commands_sent() == 0) {
        n.ours += (a1 - a0) + (a3 - a2);
      } else {
        ++n.commanded_steps;
        n.commands += env.commands_sent();
        n.command_allocs += a1 - a0;
        n.ours += a3 - a2;
      }
    } else {
      ++n.event_steps;
      n.event_allocs += (a1 - a0) + (a3 - a2);
    }
    prev_events = events;
    if (r.done || r.truncated) return n;
  }
}

}  // namespace grl_test
