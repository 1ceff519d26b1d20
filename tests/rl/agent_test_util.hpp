#pragma once
// Shared by the agent tests: the small environment, the four agents on its shape, and the
// library's episode loop returning the return.

#include <grl/env/leader_lane_env.hpp>
#include <grl/rl/agent_checkpoint.hpp>
#include <grl/rl/agents.hpp>
#include <grl/rl/episode.hpp>

namespace grl_test {

using Env = grl::LeaderLaneEnv<4, 4>;  // 8 slots: 4 HVs, up to 4 AVs
constexpr int N = Env::num_nodes;
using SmallDQN = grl::DQNAgent<N, 8, 3>;
using SmallDoubleDQN = grl::DoubleDQNAgent<N, 8, 3>;
using SmallDuelingDQN = grl::DuelingDQNAgent<N, 8, 3>;
using SmallD3QN = grl::D3QNAgent<N, 8, 3>;

/// Hyper-parameters that learn LeaderLaneEnv in a few thousand steps.
inline grl::AgentParameters fast_parameters(std::uint64_t seed = 1) {
  grl::AgentParameters p;
  p.learning_rate = 1e-3;
  p.gamma = 0.5;
  p.batch_size = 32;
  p.replay_capacity = 5000;
  p.replay_start_size = 200;
  p.update_interval = 1;
  p.target_update_interval = 10;
  p.target_update_tau = 0.1;
  p.random_steps = 200;
  p.epsilon_start = 0.3;
  p.epsilon_end = 0.02;
  p.epsilon_decay_steps = 800;
  p.exploration = grl::ExplorationMode::per_agent;
  p.seed = seed;
  return p;
}

/// One episode (grl::run_episode); learn = true explores and observes, false is greedy.
/// Returns the return.
template <class Agent>
double run_episode(Agent& agent, Env& env, std::uint64_t seed, bool learn) {
  return grl::run_episode(agent, env, seed, learn).total_reward;
}

/// Greedy return over `episodes` evaluation episodes as a fraction of the optimal return.
template <class Agent>
double greedy_ratio(Agent& agent, int episodes, std::uint64_t first_seed) {
  Env env;
  double total = 0, optimal = 0;
  for (int e = 0; e < episodes; ++e) {
    total += run_episode(agent, env, first_seed + e, false);
    optimal += env.optimal_return();
  }
  return total / optimal;
}

}  // namespace grl_test
