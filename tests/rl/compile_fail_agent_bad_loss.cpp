// Must not compile with GRL_SHOULD_FAIL: Agent's loss slot given a type without value() and
// derivative(): the LossPolicy concept refuses it at the user's line.
#include <grl/rl/agents.hpp>

struct NotALoss {
  explicit NotALoss(const grl::AgentParameters&) {}
  float value(float d) const { return d * d; }  // no derivative: the gradient would be missing
};

#ifdef GRL_SHOULD_FAIL
using Chosen = grl::Agent<grl::GraphQNetwork<8, 8, 3>, grl::PlainTarget, NotALoss>;  // error here
#else
using Chosen = grl::Agent<grl::GraphQNetwork<8, 8, 3>, grl::PlainTarget, grl::HuberLoss>;
#endif

int main() { return Chosen::num_actions == 3 ? 0 : 1; }
