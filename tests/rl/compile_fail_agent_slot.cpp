// A head passed where the target rule belongs must be refused at the user's line by the
// TargetRule concept (named policies, never positional ones).
#include <grl/rl/agents.hpp>

#ifdef GRL_SHOULD_FAIL
using Chosen = grl::Agent<grl::GraphQNetwork<8, 8, 3>, grl::DuelingHead<3>>;  // error here
#else
using Chosen = grl::Agent<grl::GraphQNetwork<8, 8, 3, float, grl::DuelingHead<3>>, grl::DoubleTarget>;
#endif

int main() { return Chosen::num_nodes == 8 ? 0 : 1; }
