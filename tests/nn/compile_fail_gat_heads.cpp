// Must not compile with GRL_SHOULD_FAIL: under Concat each head outputs Out / Heads columns,
// so Out = 30 with 4 heads is refused (static_assert naming Out, Heads and Concat), here in
// an architecture's graph_conv block.
#include <grl/grl.hpp>

struct Gat : grl::ReferenceArchitecture {
#ifdef GRL_SHOULD_FAIL
  using graph_conv = grl::GraphAttention<30, 4, grl::ReLU, grl::Concat>;
#else
  using graph_conv = grl::GraphAttention<32, 4, grl::ReLU, grl::Concat>;
#endif
};

int main() {
  grl::GraphQNetwork<8, 4, 3, float, grl::PlainHead<3>, Gat> net(1, 0);  // error here
  return static_cast<int>(net.parameters().size() == 0);
}
