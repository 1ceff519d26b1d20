// Must not compile with GRL_SHOULD_FAIL: a type that is not a layer spec in a layer slot.
#include <grl/nn/network.hpp>

struct NotALayer {};

int main() {
#ifdef GRL_SHOULD_FAIL
  using L = grl::Layers<grl::Dense<32>, NotALayer>;  // error here
#else
  using L = grl::Layers<grl::Dense<32>, grl::Dense<4>>;
#endif
  grl::Network<8, L> net(1, 0);
  return static_cast<int>(net.parameters().size() == 0);
}
