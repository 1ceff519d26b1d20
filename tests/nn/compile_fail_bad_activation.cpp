// Must not compile with GRL_SHOULD_FAIL: an activation slot given a type that is not an
// activation policy.
#include <grl/nn/network.hpp>

int main() {
#ifdef GRL_SHOULD_FAIL
  using L = grl::Layers<grl::Dense<32, float>>;  // error here
#else
  using L = grl::Layers<grl::Dense<32, grl::Identity>>;
#endif
  grl::Network<8, L> net(1, 0);
  return static_cast<int>(net.parameters().size() == 0);
}
