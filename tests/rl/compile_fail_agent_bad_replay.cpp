// Must not compile with GRL_SHOULD_FAIL: Agent's replay slot given a type that is no replay
// policy (here the sampler instead of its policy): the ReplayPolicy concept refuses it at the
// user's line.
#include <grl/rl/agents.hpp>

#ifdef GRL_SHOULD_FAIL
using Chosen = grl::Agent<grl::GraphQNetwork<8, 8, 3>, grl::PlainTarget, grl::ConfiguredLoss,
                          grl::PrioritizedSampler<8, 8, float>>;  // error here
#else
using Chosen = grl::Agent<grl::GraphQNetwork<8, 8, 3>, grl::PlainTarget, grl::ConfiguredLoss, grl::PrioritizedReplay>;
#endif

int main() { return Chosen::num_actions == 3 ? 0 : 1; }
