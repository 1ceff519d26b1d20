// Must not compile with GRL_SHOULD_FAIL: a graph layer in the policy block. After the graph
// convolution the network computes agent rows only, so every later layer must work per node;
// the ArchitectureFor concept (PerNodeLayers) refuses it at the user's line.
#include <grl/rl/q_network.hpp>

struct GraphInPolicy : grl::ReferenceArchitecture {
#ifdef GRL_SHOULD_FAIL
  using policy = grl::Layers<grl::GraphConv<32>, grl::Dense<32>>;
#else
  using policy = grl::Layers<grl::Dense<32>, grl::Dense<32>>;
#endif
};

int main() {
  grl::GraphQNetwork<8, 4, 3, float, grl::PlainHead<3>, GraphInPolicy> net(1, 0);  // error here
  return static_cast<int>(net.parameters().size() == 0);
}
