// Must not compile with GRL_SHOULD_FAIL: GraphAttention's activation slot given a type that
// is not an activation policy (the concept grl::Activation rejects it at this line).
#include <grl/nn/network.hpp>

int main() {
#ifdef GRL_SHOULD_FAIL
  using L = grl::Layers<grl::GraphAttention<32, 4, float>>;  // error here
#else
  using L = grl::Layers<grl::GraphAttention<32, 4, grl::Identity>>;
#endif
  grl::Network<8, L> net(1, 0);
  return static_cast<int>(net.parameters().size() == 0);
}
