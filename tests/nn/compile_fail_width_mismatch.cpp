// Must not compile with GRL_SHOULD_FAIL: a layer pinned to input width 64 after a layer that
// outputs 32.
#include <grl/nn/network.hpp>

int main() {
#ifdef GRL_SHOULD_FAIL
  using Bad = grl::Layers<grl::Dense<32>, grl::Dense<16>::from<64>>;
#else
  using Bad = grl::Layers<grl::Dense<32>, grl::Dense<16>::from<32>>;
#endif
  grl::Network<8, Bad> net(1, 0);  // error here
  return static_cast<int>(net.parameters().size() == 0);
}
