// Must not compile with GRL_SHOULD_FAIL: a type that is not a QHead in the head slot.
#include <grl/rl/q_network.hpp>

struct NotAHead {
  static constexpr int num_actions = 3;
};

int main() {
#ifdef GRL_SHOULD_FAIL
  using Net = grl::GraphQNetwork<40, 8, 3, float, NotAHead>;  // error here
#else
  using Net = grl::GraphQNetwork<40, 8, 3, float, grl::DuelingHead<3>>;
#endif
  Net net(1, 0);
  return static_cast<int>(net.parameters().size() == 0);
}
