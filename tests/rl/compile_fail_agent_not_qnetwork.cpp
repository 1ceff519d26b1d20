// Must not compile with GRL_SHOULD_FAIL: Agent's network slot given a type that is not a
// QNetwork (here a plain feed-forward Network, which has no batch of graphs, no Q rows per
// node and no forward-only twin); the concept refuses it at the user's line.
#include <grl/nn/network.hpp>
#include <grl/rl/agents.hpp>

#ifdef GRL_SHOULD_FAIL
using Chosen = grl::Agent<grl::Network<8, grl::Layers<grl::Dense<3>>>>;  // error here
#else
using Chosen = grl::Agent<grl::GraphQNetwork<8, 8, 3>>;
#endif

int main() { return Chosen::num_actions == 3 ? 0 : 1; }
