// Must not compile with GRL_SHOULD_FAIL: a head for 4 actions in a 3-action network.
#include <grl/rl/q_network.hpp>

int main() {
#ifdef GRL_SHOULD_FAIL
  using Net = grl::GraphQNetwork<40, 8, 3, float, grl::PlainHead<4>>;  // error here
#else
  using Net = grl::GraphQNetwork<40, 8, 3, float, grl::PlainHead<3>>;
#endif
  Net net(1, 0);
  return static_cast<int>(net.parameters().size() == 0);
}
