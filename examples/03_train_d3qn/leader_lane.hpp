#pragma once
// Part of example 03, reused by examples 06 and 07: fast hyper-parameters for the SUMO-free
// LeaderLaneEnv, the agent protocol as one episode, and greedy evaluation against the
// environment's known optimum.

#include <grl/grl.hpp>

#include <cstdint>

namespace example {

using Env = grl::LeaderLaneEnv<4, 4>;  // 8 slots: HVs 0..3, AVs 4..7
constexpr int N = Env::num_nodes, F = Env::num_features, A = Env::num_actions;

/// The paper's values are tuned for 150 SUMO episodes; this toy task wants fast updates.
/// Defaults live in one struct: derive from it (or assign fields) to change some.
struct FastParameters : grl::AgentParameters {
  FastParameters() {
    learning_rate = 1e-3;
    gamma = 0.5;
    replay_capacity = 5000;
    replay_start_size = 200;
    update_interval = 1;  // an update every step
    target_update_interval = 10;
    target_update_tau = 0.1;
    random_steps = 200;   // uniform random actions first,
    epsilon_start = 0.3;  // then ε decays linearly to 0.02
    epsilon_end = 0.02;
    epsilon_decay_steps = 800;
    exploration = grl::ExplorationMode::per_agent;
    seed = 3;
  }
};

/// One episode of the agent protocol (a = act(s); r = env.step(a); observe(s, a, r, s', r)),
/// as grl::run_episode runs it. learn = true: explore and observe (the agent updates inside
/// observe); false: greedy, no learning. Returns the episode's return.
template <class Agent>
double run_episode(Agent& agent, Env& env, std::uint64_t seed, bool learn) {
  return grl::run_episode(agent, env, seed, learn).total_reward;
}

/// Greedy return over 100 evaluation episodes (seeds never used in training) divided by
/// their optimal return.
template <class Agent>
double greedy_ratio(Agent& agent) {
  Env env;
  double total = 0, optimal = 0;
  for (std::uint64_t e = 0; e < 100; ++e) {
    total += run_episode(agent, env, 1'000'000 + e, false);
    optimal += env.optimal_return();
  }
  return total / optimal;
}

}  // namespace example
