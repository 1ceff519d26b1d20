// Must not compile with GRL_SHOULD_FAIL: GraphAttention's head combination given a policy of
// another slot (a bias policy, as when arguments are passed in the wrong order); the concept
// grl::HeadCombination accepts only Concat and Mean.
#include <grl/nn/network.hpp>

int main() {
#ifdef GRL_SHOULD_FAIL
  using L = grl::Layers<grl::GraphAttention<32, 4, grl::ReLU, grl::WithBias>>;  // error here
#else
  using L = grl::Layers<grl::GraphAttention<32, 4, grl::ReLU, grl::Mean, grl::WithBias>>;
#endif
  grl::Network<8, L> net(1, 0);
  return static_cast<int>(net.parameters().size() == 0);
}
