// The four agents learn the SUMO-free LeaderLaneEnv (where only the graph tells an AV its
// best action) to ≥ 90 % of the optimal return within a fixed budget and seed.

#include "agent_test_util.hpp"

#include <doctest/doctest.h>

#include <cstdio>

using namespace grl_test;

TEST_CASE_TEMPLATE("reaches 90% of the optimal return on LeaderLaneEnv", Agent, SmallDQN,
                   SmallDoubleDQN, SmallDuelingDQN, SmallD3QN) {
  Agent agent(fast_parameters(3));
  Env env;
  const double before = greedy_ratio(agent, 100, 1'000'000);
  std::uint64_t seed = 1;
  while (agent.steps() < 1500) run_episode(agent, env, seed++, true);
  const double after = greedy_ratio(agent, 100, 1'000'000);
  MESSAGE("greedy return / optimal: " << before << " before, " << after << " after "
          << agent.steps() << " steps, " << agent.updates() << " updates");
  CHECK(before < 0.6);
  CHECK(after >= 0.9);
}
