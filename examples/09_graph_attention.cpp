// Example 09: swap the graph convolution for graph attention and train D3QN with it.
//
// Teaches: an architecture's graph block is one type. Deriving from ReferenceArchitecture and
// naming grl::GraphAttention<32, 4, grl::ReLU, grl::Mean> as graph_conv gives a D3QN agent
// whose 32-wide graph block is four attention heads (Veličković et al. 2018, PyG's GATConv),
// averaged; everything else (encoder, skip connection, policy MLP, dueling head, agent
// protocol) stays as in example 03. GraphSage is swapped in the same way
// (using graph_conv = grl::GraphSage<32>;).
//
// Attention reads the adjacency's pattern (self-loops of present nodes included) rather than
// Â's values: each AV weighs its own row and its leader's by learned scores instead of the
// fixed 1/sqrt(d_i d_j). The task is example 03's LeaderLaneEnv (each AV must pick its
// leader's lane, which only the graph edge tells it), with the same loop, parameters and
// evaluation (03_train_d3qn/leader_lane.hpp); the program prints the learning curve and exits 1
// unless the greedy policy reaches 90 % of the optimum, 03's criterion (with the agent seeds
// 1 to 8 it reaches 100 % by step 750; about 0.7 s in Release).

#include "03_train_d3qn/leader_lane.hpp"  // FastParameters, run_episode, greedy_ratio

#include <grl/grl.hpp>

#include <cstdint>
#include <cstdio>

namespace {

// The reference network with a 4-head attention block in place of the GCN (32 -> 32, each
// head 32 wide, heads averaged, bias as PyG, ReLU after).
struct Gat : grl::ReferenceArchitecture {
  using graph_conv = grl::GraphAttention<32, 4, grl::ReLU, grl::Mean>;
};
using Agent = grl::D3QNAgent<example::N, example::F, example::A, float, Gat>;

}  // namespace

int main() {
  Agent agent{example::FastParameters{}};
  example::Env env;
  std::printf("network: %s\n\n", agent.shape_signature().c_str());
  std::printf("%6s %8s %8s %9s %10s %8s\n", "steps", "episodes", "updates", "epsilon", "mean loss", "greedy");
  std::printf("%6d %8d %8d %9s %10s %7.1f%%\n", 0, 0, 0, "-", "-", 100 * example::greedy_ratio(agent));
  std::uint64_t episode = 0;
  double ratio = 0;
  for (std::int64_t next_report = 150; next_report <= 1500; next_report += 150) {
    while (agent.steps() < next_report) example::run_episode(agent, env, ++episode, true);
    const grl::EpisodeStats stats = agent.take_episode_stats();
    ratio = example::greedy_ratio(agent);
    std::printf("%6lld %8llu %8lld %9.3f %10.4f %7.1f%%\n", static_cast<long long>(agent.steps()),
                static_cast<unsigned long long>(episode), static_cast<long long>(agent.updates()),
                agent.epsilon(), stats.mean_loss, 100 * ratio);
  }
  std::printf("\nfinal greedy return: %.1f%% of the optimum (random play: about 33%%)\n", 100 * ratio);
  if (ratio < 0.9) {
    std::printf("FAILED: expected at least 90%% of the optimum\n");
    return 1;
  }
  std::printf("OK: D3QN with graph attention learned to read its leader's lane through the graph\n");
  return 0;
}
