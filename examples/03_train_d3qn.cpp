// Example 03: train D3QN on the SUMO-free environment and watch it learn.
//
// Teaches: the agent protocol every trainer follows (a = act(s); r = env.step(a);
// observe(s, a, r, s', result)), how AgentParameters configures the agent (derive or assign:
// here small, fast values instead of the paper's), and how to evaluate greedily.
//
// The loop and the parameters are in 03_train_d3qn/leader_lane.hpp (examples 06 and 07 reuse
// them). The environment, LeaderLaneEnv<4 AVs, 4 HVs>, is learnable in seconds and has a known
// optimum: each AV must pick the lane of its leader, an HV it sees only through its graph
// edge (all AVs have identical features). An episode's best return, optimal_return(), is one
// per step; a random policy earns a third of it. The program prints the learning curve
// (greedy return over 100 fixed evaluation episodes as a fraction of their optimum) and
// exits 1 unless the final policy reaches 90% of the optimum.

#include "03_train_d3qn/leader_lane.hpp"  // FastParameters, run_episode, greedy_ratio: read it

#include <grl/grl.hpp>

#include <cstdint>
#include <cstdio>

namespace {

using example::Env;
// D3QN = double-DQN target + dueling head, on the reference network, for this shape.
using Agent = grl::D3QNAgent<example::N, example::F, example::A>;

}  // namespace

int main() {
  Agent agent{example::FastParameters{}};
  Env env;
  std::printf("%6s %8s %8s %9s %10s %8s\n", "steps", "episodes", "updates", "epsilon",
              "mean loss", "greedy");
  std::printf("%6d %8d %8d %9s %10s %7.1f%%\n", 0, 0, 0, "-", "-", 100 * example::greedy_ratio(agent));
  std::uint64_t episode = 0;
  double ratio = 0;
  for (std::int64_t next_report = 150; next_report <= 1500; next_report += 150) {
    while (agent.steps() < next_report) example::run_episode(agent, env, ++episode, true);
    const grl::EpisodeStats stats = agent.take_episode_stats();  // since the last report
    ratio = example::greedy_ratio(agent);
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
