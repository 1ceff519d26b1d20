// The agent with n-step returns: the discounts it applies (a fixed point whose TD error is 0
// for every walk length), learning and determinism.

#include "agent_test_util.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using namespace grl_test;

namespace {

using Obs = Env::observation_type;

/// Q ≡ c for every present slot and action, online and target: the head's weights 0, its
/// biases c (dueling: V = c, A = 0).
template <class Agent>
void constant_q(Agent& agent, float c) {
  constexpr bool dueling = std::is_same_v<typename Agent::network_type::head_type, grl::DuelingHead<3>>;
  constexpr int outputs = dueling ? 4 : 3;
  auto head = agent.network().parameters().last(32 * outputs + outputs);
  std::fill(head.begin(), head.end(), 0.0f);
  if (dueling) {
    *(head.end() - outputs) = c;
  } else {
    std::fill(head.end() - outputs, head.end(), c);
  }
  auto online = agent.network().parameters();
  auto target = agent.target_network().parameters();
  std::copy(online.begin(), online.end(), target.begin());
}

/// Slots 4 and 5 (AVs) present, features tagged by t so that no two states are equal.
Obs av_state(int t, bool second_av = true) {
  Obs s;
  for (int n : {4, 5}) {
    if (n == 5 && !second_av) continue;
    s.mask(n) = 1;
    s.adjacency(n, n) = 1;
    s.features(n, 0) = static_cast<float>(t) * 0.01f;
    s.features(n, 1) = 1.0f;
  }
  return s;
}

/// Parameters for driving observe() by hand: no update runs on its own.
grl::AgentParameters manual(int n_step) {
  grl::AgentParameters p = fast_parameters(5);
  p.gamma = 0.5;
  p.replay_capacity = 64;
  p.replay_start_size = 64;
  p.update_interval = 1'000'000;
  p.target_update_interval = 1'000'000;
  p.batch_size = 16;
  p.n_step = n_step;
  return p;
}

template <class Agent>
struct Traced {
  std::vector<double> losses;
  std::vector<float> parameters;
  bool operator==(const Traced&) const = default;
};

template <class Agent>
Traced<Agent> trace(const grl::AgentParameters& p, int steps) {
  Agent agent(p);
  Env env;
  Traced<Agent> t;
  std::uint64_t e = 1;
  while (agent.steps() < steps) {
    run_episode(agent, env, e++, true);
    const auto stats = agent.take_episode_stats();
    if (stats.updates > 0) t.losses.push_back(stats.mean_loss);  // NaN without updates
  }
  const auto params = agent.network().parameters();
  t.parameters.assign(params.begin(), params.end());
  return t;
}

}  // namespace

TEST_CASE_TEMPLATE("n-step: at the fixed point Q = r / (1 - gamma) every walk length gives a zero TD error", Agent,
                   SmallDQN, SmallD3QN) {
  // Reward 1 every step, γ = 0.5, Q ≡ 2: y = Σ_{k<m} γ^k + γ^m · 2 = 2 for every m, exactly in
  // binary. One episode of 20 steps truncated, then one still running: walks of 1..n steps
  // (shorter at the two episode ends). Applying γ instead of γ^m, or summing the rewards
  // without discount, would miss 2 for m > 1.
  for (int n : {1, 2, 3, 5}) {
    CAPTURE(n);
    Agent agent(manual(n));
    constant_q(agent, 2.0f);
    for (int t = 0; t < 20; ++t) agent.observe(av_state(t), grl::ActionVector<N>::Ones(), 1.0, av_state(t + 1), {1.0, false, t == 19});
    for (int t = 30; t < 36; ++t) agent.observe(av_state(t), grl::ActionVector<N>::Ones(), 1.0, av_state(t + 1), {1.0, false, false});
    for (int u = 0; u < 3; ++u) {
      constant_q(agent, 2.0f);  // undo the previous update's step
      CHECK(agent.update() == 0.0);
    }
  }
  // The contrast: an AV that leaves ends its return without bootstrap, so y = G ≠ 2.
  Agent agent(manual(3));
  constant_q(agent, 2.0f);
  for (int t = 0; t < 20; ++t) {
    agent.observe(av_state(t), grl::ActionVector<N>::Ones(), 1.0, av_state(t + 1, t % 4 != 3), {1.0, false, false});
    if (t % 4 == 3) agent.observe(av_state(t + 1, false), grl::ActionVector<N>::Ones(), 1.0, av_state(t + 100), {1.0, false, true});
  }
  CHECK(agent.update() > 0.0);
}

TEST_CASE_TEMPLATE("n-step returns: same seed, same run; and another run than one-step", Agent, SmallD3QN) {
  grl::AgentParameters p = fast_parameters(4);
  p.n_step = 3;
  const auto a = trace<Agent>(p, 400);
  REQUIRE(a.losses.size() > 20);
  CHECK(a == trace<Agent>(p, 400));
  p.n_step = 1;
  const auto one_step = trace<Agent>(p, 400);
  CHECK_FALSE(one_step.parameters == a.parameters);
}

TEST_CASE_TEMPLATE("n-step returns learn LeaderLaneEnv", Agent, SmallD3QN) {
  grl::AgentParameters p = fast_parameters(3);
  p.n_step = 3;
  Agent agent(p);
  Env env;
  std::uint64_t seed = 1;
  while (agent.steps() < 1500) run_episode(agent, env, seed++, true);
  const double after = greedy_ratio(agent, 100, 1'000'000);
  MESSAGE("n_step " << p.n_step << ": greedy return / optimal " << after);
  CHECK(after >= 0.9);
}
