// Example 03: train D3QN on the SUMO-free environment and watch it learn.
//
// Teaches: the agent protocol every trainer follows (a = act(s); r = env.step(a);
// observe(s, a, r, s', result)), how AgentParameters configures the agent (derive or assign:
// here small, fast values instead of the paper's), and how to evaluate greedily.
//
// The environment, LeaderLaneEnv<4 AVs, 4 HVs>, is learnable in seconds and has a known
// optimum: each AV must pick the lane of its leader, an HV it sees only through its graph
// edge (all AVs have identical features). An episode's best return, optimal_return(), is one
// per step; a random policy earns a third of it. The program prints the learning curve
// (greedy return over 100 fixed evaluation episodes as a fraction of their optimum) and
// exits 1 unless the final policy reaches 90% of the optimum.

#include <grl/grl.hpp>

#include <cstdint>
#include <cstdio>

namespace {

using Env = grl::LeaderLaneEnv<4, 4>;  // 8 slots: HVs 0..3, AVs 4..7
// D3QN = double-DQN target + dueling head, on the reference network, for this shape.
using Agent = grl::D3QNAgent<Env::num_nodes, Env::num_features, Env::num_actions>;

// The paper's values are tuned for 150 SUMO episodes; this toy task wants fast updates.
struct FastParameters : grl::AgentParameters {
  FastParameters() {
    learning_rate = 1e-3;
    gamma = 0.5;
    replay_capacity = 5000;
    replay_start_size = 200;
    update_interval = 1;         // an update every step
    target_update_interval = 10;
    target_update_tau = 0.1;
    random_steps = 200;          // uniform random actions first
    epsilon_start = 0.3;         // then ε decays linearly to 0.02
    epsilon_end = 0.02;
    epsilon_decay_steps = 800;
    exploration = grl::ExplorationMode::per_agent;
    seed = 3;
  }
};

// One episode; learn = true explores and observes, false acts greedily. Returns the return.
double run_episode(Agent& agent, Env& env, std::uint64_t seed, bool learn) {
  Env::observation_type s = env.reset(seed);
  double total = 0;
  for (;;) {
    const Agent::actions_type a = agent.act(s, /*explore=*/learn);
    const grl::StepResult r = env.step(a);
    if (learn) agent.observe(s, a, r.reward, env.observation(), r);
    total += r.reward;
    s = env.observation();  // copy: the environment overwrites its observation each step
    if (r.done || r.truncated) return total;
  }
}

// Greedy return over 100 evaluation episodes (seeds never used in training) / their optimum.
double greedy_ratio(Agent& agent) {
  Env env;
  double total = 0, optimal = 0;
  for (std::uint64_t e = 0; e < 100; ++e) {
    total += run_episode(agent, env, 1'000'000 + e, false);
    optimal += env.optimal_return();
  }
  return total / optimal;
}

}  // namespace

int main() {
  Agent agent{FastParameters{}};
  Env env;
  std::printf("%6s %8s %8s %9s %10s %8s\n", "steps", "episodes", "updates", "epsilon",
              "mean loss", "greedy");
  std::printf("%6d %8d %8d %9s %10s %7.1f%%\n", 0, 0, 0, "-", "-", 100 * greedy_ratio(agent));
  std::uint64_t episode = 0;
  double ratio = 0;
  for (std::int64_t next_report = 150; next_report <= 1500; next_report += 150) {
    while (agent.steps() < next_report) run_episode(agent, env, ++episode, true);
    const grl::EpisodeStats stats = agent.take_episode_stats();  // since the last report
    ratio = greedy_ratio(agent);
    std::printf("%6lld %8llu %8lld %9.3f %10.4f %7.1f%%\n", static_cast<long long>(agent.steps()),
                static_cast<unsigned long long>(episode), static_cast<long long>(agent.updates()),
                agent.epsilon(), stats.mean_loss, 100 * ratio);
  }
  std::printf("\nfinal greedy return: %.1f%% of the optimum (random play: about 33%%)\n",
              100 * ratio);
  if (ratio < 0.9) {
    std::printf("FAILED: expected at least 90%% of the optimum\n");
    return 1;
  }
  std::printf("OK: D3QN learned to read its leader's lane through the graph\n");
  return 0;
}
