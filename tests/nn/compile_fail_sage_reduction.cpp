// Must not compile with GRL_SHOULD_FAIL: GraphSage's neighbour reduction given Concat (a head
// combination); the concept grl::NeighbourReduction accepts Mean and Sum.
#include <grl/nn/network.hpp>

int main() {
#ifdef GRL_SHOULD_FAIL
  using L = grl::Layers<grl::GraphSage<32, grl::Concat>>;  // error here
#else
  using L = grl::Layers<grl::GraphSage<32, grl::Sum>>;
#endif
  grl::Network<8, L> net(1, 0);
  return static_cast<int>(net.parameters().size() == 0);
}
