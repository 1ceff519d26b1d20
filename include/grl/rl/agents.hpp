#pragma once
// The four agents of the paper as aliases. Naming rule: the target rule (plain / double)
// and the head (plain / dueling) are the two policies; DQN = plain + plain, Double DQN =
// double + plain, Dueling DQN = plain + dueling, D3QN = double + dueling. The short
// lower-case names are the ones the command line and the benchmarks use. The replay policy
// (UniformReplay, the paper's, or PrioritizedReplay) is the last, optional parameter.

#include <grl/rl/agent.hpp>
#include <grl/rl/heads.hpp>
#include <grl/rl/q_network.hpp>

namespace grl {

/// The four agents for any shape, scalar, architecture and replay policy.
template <int N, int F, int A, class Scalar = float, QNetworkArchitecture Arch = ReferenceArchitecture,
          ReplayPolicy Replay = UniformReplay>
using DQNAgent = Agent<GraphQNetwork<N, F, A, Scalar, PlainHead<A>, Arch>, PlainTarget, ConfiguredLoss, Replay>;
template <int N, int F, int A, class Scalar = float, QNetworkArchitecture Arch = ReferenceArchitecture,
          ReplayPolicy Replay = UniformReplay>
using DoubleDQNAgent = Agent<GraphQNetwork<N, F, A, Scalar, PlainHead<A>, Arch>, DoubleTarget, ConfiguredLoss, Replay>;
template <int N, int F, int A, class Scalar = float, QNetworkArchitecture Arch = ReferenceArchitecture,
          ReplayPolicy Replay = UniformReplay>
using DuelingDQNAgent = Agent<GraphQNetwork<N, F, A, Scalar, DuelingHead<A>, Arch>, PlainTarget, ConfiguredLoss, Replay>;
template <int N, int F, int A, class Scalar = float, QNetworkArchitecture Arch = ReferenceArchitecture,
          ReplayPolicy Replay = UniformReplay>
using D3QNAgent = Agent<GraphQNetwork<N, F, A, Scalar, DuelingHead<A>, Arch>, DoubleTarget, ConfiguredLoss, Replay>;

/// The paper's agents on the reference network (N = 40 slots, F = 8 features, A = 3).
using DQN = DQNAgent<40, 8, 3>;
using DoubleDQN = DoubleDQNAgent<40, 8, 3>;
using DuelingDQN = DuelingDQNAgent<40, 8, 3>;
using D3QN = D3QNAgent<40, 8, 3>;
using dqn = DQN;
using double_dqn = DoubleDQN;
using dueling_dqn = DuelingDQN;
using d3qn = D3QN;

}  // namespace grl
