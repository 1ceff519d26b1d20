// No heap allocation in act, observe (replay push, update, target sync) and update once the
// agent is warmed up and its replay ring is full: counted through the global operator new
// and Eigen's own allocator (EIGEN_RUNTIME_NO_MALLOC with an eigen_assert that counts, so it
// also works with NDEBUG). The reference 40-node networks, as in the benchmarks.

#include <atomic>
#include <optional>

namespace {
std::atomic<long> eigen_refusals{0};
}  // namespace
inline void grl_test_eigen_assert_failed() { ++eigen_refusals; }

// Eigen checks its allocations through eigen_assert, which NDEBUG removes: count instead.
#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x)                         \
  do {                                          \
    if (!(x)) ::grl_test_eigen_assert_failed(); \
  } while (false)

#include "alloc_counter.hpp"  // tests/support: the global operator new counter

#include <grl/env/leader_lane_env.hpp>
#include <grl/rl/agents.hpp>

#include <doctest/doctest.h>

namespace {

using Env = grl::LeaderLaneEnv<20, 20>;  // 40 slots like the ramp scenario

grl::AgentParameters warm_parameters() {
  grl::AgentParameters p;
  p.learning_rate = 1e-3;
  p.batch_size = 32;
  p.replay_capacity = 80;  // small, so the ring is full (no more growth) after warm-up
  p.replay_start_size = 40;
  p.update_interval = 3;
  p.target_update_interval = 5;
  p.random_steps = 50;
  p.exploration = grl::ExplorationMode::per_agent;
  return p;
}

/// Runs `steps` agent steps; returns the allocations counted while doing so.
using SlotRewards = Eigen::Array<double, Env::num_nodes, 1>;

template <class Agent>
long steady_allocations(Agent& agent, Env& env, typename Env::observation_type& s,
                        std::uint64_t& episode, int steps, bool count,
                        const SlotRewards* slot_rewards = nullptr) {
  eigen_refusals = 0;
  std::optional<grl_test::AllocationGuard> guard;
  if (count) guard.emplace();
  for (int t = 0; t < steps; ++t) {
    const auto a = agent.act(s);
    const grl::StepResult r = env.step(a);
    if (slot_rewards)
      agent.observe(s, a, r.reward, *slot_rewards, env.observation(), r);
    else
      agent.observe(s, a, r.reward, env.observation(), r);
    if (t % 10 == 0) {
      agent.update();
      agent.sync_target();
      (void)agent.act(s, false);
    }
    s = (r.done || r.truncated) ? env.reset(++episode) : env.observation();
  }
  const long heap = guard ? static_cast<long>(guard->stop()) : 0;
  return heap + eigen_refusals;
}

}  // namespace

TEST_CASE_TEMPLATE("act, observe and update allocate nothing in steady state", Agent, grl::dqn,
                   grl::double_dqn, grl::dueling_dqn, grl::d3qn) {
  Agent agent(warm_parameters());
  Env env;
  std::uint64_t episode = 1;
  auto s = env.reset(episode);
  steady_allocations(agent, env, s, episode, 100, false);  // replay full, ε-greedy phase
  REQUIRE(agent.replay().stored_states() == 80);
  REQUIRE(agent.updates() > 10);
  // The probes must see allocations, or a zero below would prove nothing.
  eigen_refusals = 0;
  std::size_t heap = 0;
  {
    grl_test::AllocationGuard probe_guard;
    auto* probe = new int(1);
    Eigen::VectorXf eigen_probe(16);
    heap = probe_guard.stop();
    delete probe;
  }
  CHECK(heap == 1);
  CHECK(eigen_refusals == 1);
  const auto updates = agent.updates();
  CHECK(steady_allocations(agent, env, s, episode, 30, true) == 0);
  CHECK(agent.updates() - updates >= 10);  // the window did run updates
  const SlotRewards per_slot = SlotRewards::LinSpaced(Env::num_nodes, -1.0, 1.0);
  CHECK(steady_allocations(agent, env, s, episode, 30, true, &per_slot) == 0);  // the per-slot path
}

// n-step returns and prioritized replay: the walks, the sum tree's sampling and its priority
// updates run on storage sized at construction or grown during warm-up.
using PerDQN = grl::DQNAgent<40, 8, 3, float, grl::ReferenceArchitecture, grl::PrioritizedReplay>;
using PerD3QN = grl::D3QNAgent<40, 8, 3, float, grl::ReferenceArchitecture, grl::PrioritizedReplay>;
TEST_CASE_TEMPLATE("n-step returns and prioritized replay allocate nothing in steady state", Agent, grl::d3qn, PerDQN,
                   PerD3QN) {
  grl::AgentParameters p = warm_parameters();
  p.n_step = 3;
  Agent agent(p);
  Env env;
  std::uint64_t episode = 1;
  auto s = env.reset(episode);
  steady_allocations(agent, env, s, episode, 100, false);
  REQUIRE(agent.replay().stored_states() == 80);
  const auto updates = agent.updates();
  CHECK(steady_allocations(agent, env, s, episode, 30, true) == 0);
  CHECK(agent.updates() - updates >= 10);
  const SlotRewards per_slot = SlotRewards::LinSpaced(Env::num_nodes, -1.0, 1.0);
  CHECK(steady_allocations(agent, env, s, episode, 30, true, &per_slot) == 0);
}
