// The agent with n-step returns and with prioritized replay: the discounts it applies (a fixed
// point whose TD error is 0 for every walk length), the priorities it writes back, learning,
// determinism, and checkpoints that resume bit-identically with the priorities.

#include "agent_test_util.hpp"
#include "scratch_dir.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <vector>

using namespace grl_test;
namespace fs = std::filesystem;

namespace {

using PerD3QN = grl::D3QNAgent<N, 8, 3, float, grl::ReferenceArchitecture, grl::PrioritizedReplay>;
using PerDQN = grl::DQNAgent<N, 8, 3, float, grl::ReferenceArchitecture, grl::PrioritizedReplay>;
using Obs = Env::observation_type;
using SlotRewards = Eigen::Array<double, N, 1>;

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

SmallD3QN trained_uniform(const grl::AgentParameters& p) {
  SmallD3QN agent(p);
  Env env;
  for (std::uint64_t e = 1; agent.steps() < 100; ++e) run_episode(agent, env, e, true);
  return agent;
}

}  // namespace

TEST_CASE_TEMPLATE("n-step: at the fixed point Q = r / (1 - gamma) every walk length gives a zero TD error", Agent,
                   SmallDQN, SmallD3QN, PerDQN, PerD3QN) {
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

TEST_CASE("prioritized replay: each replayed transition's priority becomes (max over its AVs |delta| + eps)^alpha") {
  // Q ≡ 2, γ = 0.5, one-step: δ_i = 2 − (r_i + 1) = 1 − r_i for each AV slot. Slot 4 earns
  // 1 + t/8 (|δ| = t/8), slot 5 earns 1 − (t mod 3)/2 (|δ| = (t mod 3)/2); the HV slots' rewards
  // (100) are never read.
  grl::AgentParameters p = manual(1);
  p.priority_alpha = 0.5;
  p.priority_epsilon = 0.001;
  PerDQN agent(p);
  constant_q(agent, 2.0f);
  auto expected = [](int t) { return std::max(t / 8.0, (t % 3) / 2.0); };
  for (int t = 0; t < 40; ++t) {
    SlotRewards r = SlotRewards::Constant(100.0);
    r(4) = 1.0 + t / 8.0;
    r(5) = 1.0 - (t % 3) / 2.0;
    agent.observe(av_state(t), grl::ActionVector<N>::Ones(), r(4) + r(5), r, av_state(t + 1), {0.0, false, false});
  }
  const auto& tree = agent.sampler().tree();
  for (std::int64_t q = 0; q < 40; ++q) CHECK(tree.get(q) == 1.0);  // new: the largest so far, 1
  CHECK(tree.get(40) == 0.0);                                          // the newest state
  agent.update();
  int replayed = 0;
  for (int t = 0; t < 40; ++t) {
    CAPTURE(t);
    const double leaf = tree.get(t);  // one episode from position 0: state t sits at t
    if (leaf == 1.0) continue;        // not in this batch
    ++replayed;
    CHECK(leaf == doctest::Approx(std::sqrt(expected(t) + 0.001)).epsilon(1e-6));
  }
  CHECK(replayed >= 8);  // 16 draws over 40 transitions
  CHECK(agent.sampler().max_priority() >= 1.0);
}

TEST_CASE_TEMPLATE("prioritized replay and n-step returns: same seed, same run, and another run than uniform", Agent,
                   SmallD3QN, PerD3QN) {
  grl::AgentParameters p = fast_parameters(4);
  p.n_step = 3;
  p.priority_beta_steps = 300;
  const auto a = trace<Agent>(p, 400);
  REQUIRE(a.losses.size() > 20);
  CHECK(a == trace<Agent>(p, 400));
  p.n_step = 1;
  const auto one_step = trace<Agent>(p, 400);
  CHECK_FALSE(one_step.parameters == a.parameters);
  if constexpr (std::is_same_v<Agent, PerD3QN>) CHECK_FALSE(trace<SmallD3QN>(p, 400).parameters == one_step.parameters);
}

TEST_CASE_TEMPLATE("prioritized replay and n-step returns learn LeaderLaneEnv", Agent, SmallD3QN, PerDQN, PerD3QN) {
  grl::AgentParameters p = fast_parameters(3);
  p.n_step = std::is_same_v<Agent, PerDQN> ? 1 : 3;
  p.priority_beta_steps = 1500;
  Agent agent(p);
  Env env;
  std::uint64_t seed = 1;
  while (agent.steps() < 1500) run_episode(agent, env, seed++, true);
  const double after = greedy_ratio(agent, 100, 1'000'000);
  MESSAGE("n_step " << p.n_step << ", replay " << std::string(Agent::replay_policy::name) << ": greedy return / optimal " << after);
  CHECK(after >= 0.9);
}

TEST_CASE("prioritized replay: save and load restores the priorities and training continues bit-identically") {
  grl::AgentParameters p = fast_parameters(11);
  p.random_steps = 40;
  p.replay_start_size = 40;
  p.n_step = 3;
  p.priority_beta_steps = 500;
  PerD3QN agent(p);
  Env env;
  for (std::uint64_t e = 100; agent.steps() < 150; ++e) run_episode(agent, env, e, true);
  const grl_test::ScratchDir dir("agent_per_checkpoint");
  const auto path = dir.path() / "per.ckpt";
  grl::save_checkpoint(agent, path, true);
  grl::AgentParameters other_seed = p;
  other_seed.seed = 99;
  PerD3QN restored(other_seed);
  grl::load_checkpoint(restored, path);
  const auto stored = agent.replay().stored_states();
  for (std::int64_t q = 0; q < stored; ++q) CHECK(restored.sampler().tree().get(q) == agent.sampler().tree().get(q));
  CHECK(restored.sampler().tree().total() == agent.sampler().tree().total());
  CHECK(restored.sampler().max_priority() == agent.sampler().max_priority());
  for (int e = 0; e < 5; ++e) {
    Env e1, e2;
    CHECK(run_episode(agent, e1, 500 + e, true) == run_episode(restored, e2, 500 + e, true));
  }
  CHECK(agent.take_episode_stats().mean_loss == restored.take_episode_stats().mean_loss);
  CHECK(std::equal(agent.network().parameters().begin(), agent.network().parameters().end(),
                   restored.network().parameters().begin()));
  CHECK(restored.sampler().tree().total() == agent.sampler().tree().total());

  SUBCASE("a replay and its priorities go together: the other policy refuses them") {
    SmallD3QN uniform(p);
    CHECK_THROWS_WITH_AS(grl::load_checkpoint(uniform, path), doctest::Contains("this agent's replay is uniform"),
                         grl::io::CheckpointError);
    CHECK(uniform.replay().size() == 0);
    const auto uniform_path = dir.path() / "uniform.ckpt";
    grl::save_checkpoint(trained_uniform(p), uniform_path, true);
    PerD3QN per(p);
    CHECK_THROWS_WITH_AS(grl::load_checkpoint(per, uniform_path),
                         doctest::Contains("a replay without priorities"), grl::io::CheckpointError);
  }
  SUBCASE("without the replay the weights load into either policy") {
    grl::save_checkpoint(agent, path, false);
    SmallD3QN uniform(p);
    CHECK_NOTHROW(grl::load_checkpoint(uniform, path));
    PerD3QN per(p);
    CHECK_NOTHROW(grl::load_checkpoint(per, path));
    CHECK(per.replay().size() == 0);
    CHECK(per.sampler().tree().total() == 0.0);
  }
}
