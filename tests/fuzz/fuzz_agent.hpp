#pragma once
// The agent the checkpoint fuzzer loads into: the real Agent (D3QN: double target, dueling
// head) on a tiny architecture, so a whole valid checkpoint with a replay section is a few
// KB and libFuzzer's mutations reach every section instead of drowning in weights. The file
// format and the loading code are the same for every network size.

#include <grl/rl/agent.hpp>
#include <grl/rl/agent_checkpoint.hpp>
#include <grl/rl/heads.hpp>
#include <grl/rl/q_network.hpp>

namespace grl_test {

struct TinyArchitecture {
  using encoder = grl::Layers<grl::Dense<4>>;
  using graph_conv = grl::GraphConv<4, grl::ReLU, grl::NoBias>;
  using graph_fc = grl::Layers<grl::Dense<4>>;
  using policy = grl::Layers<grl::Dense<4>>;
};

inline constexpr int nodes = 4;
inline constexpr int features = 3;
using TinyAgent = grl::Agent<grl::GraphQNetwork<nodes, features, 3, float, grl::DuelingHead<3>, TinyArchitecture>,
                             grl::DoubleTarget>;

/// Small replay (two chunks at most) and a batch that a few transitions can fill.
inline grl::AgentParameters tiny_parameters() {
  grl::AgentParameters p;
  p.batch_size = 2;
  p.replay_capacity = 16;
  p.replay_start_size = 2;
  p.random_steps = 4;
  p.update_interval = 1;
  p.target_update_interval = 3;
  p.seed = 7;
  return p;
}

/// A deterministic observation: every slot present, a ring of edges, varied features.
inline TinyAgent::observation_type tiny_observation(int t) {
  TinyAgent::observation_type s;
  s.features.setZero();
  s.adjacency.setZero();
  s.mask.setZero();
  for (int n = 0; n < nodes; ++n) {
    for (int f = 0; f < features; ++f) s.features(n, f) = static_cast<float>((n + 1) * (f + 2) + t) / 16.0f;
    s.adjacency(n, n) = 1;
    s.adjacency(n, (n + 1) % nodes) = 1;
    s.adjacency((n + 1) % nodes, n) = 1;
    s.mask(n) = (n + t) % 3 != 0 ? 1 : 0;
  }
  return s;
}

}  // namespace grl_test
