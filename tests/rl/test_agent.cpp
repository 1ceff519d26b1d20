// The agent: determinism, schedule, heads and masking seen through the agent, episode
// statistics, parameter checks, the reference aliases and target syncs (its checkpoints:
// test_agent_checkpoint.cpp).

#include "agent_test_util.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

using namespace grl_test;

namespace {

/// Everything a run produces that must be bit-identical between two runs with one seed.
struct Trace {
  std::vector<std::int32_t> actions;
  std::vector<double> losses;
  std::vector<float> parameters;
  bool operator==(const Trace&) const = default;
};

/// How the trace's agent receives its rewards: the shared one, every slot the shared one
/// through the per-slot overload, or the shared one plus the slot's index (per slot).
enum class Rewards { shared, per_slot_equal, per_slot_distinct };

template <class Agent>
Trace run(std::uint64_t seed, int steps, Rewards rewards = Rewards::shared) {
  grl::AgentParameters p = fast_parameters(seed);
  p.random_steps = 50;
  p.replay_start_size = 50;
  p.update_interval = 2;
  Agent agent(p);
  Env env;
  Trace t;
  std::uint64_t episode = 1;
  auto s = env.reset(episode);
  while (agent.steps() < steps) {
    const auto a = agent.act(s);
    for (int n = 0; n < N; ++n) t.actions.push_back(a(n));
    const auto r = env.step(a);
    const auto updates = agent.updates();
    if (rewards == Rewards::shared) {
      agent.observe(s, a, r.reward, env.observation(), r);
    } else {
      Eigen::Array<double, N, 1> per_slot = Eigen::Array<double, N, 1>::Constant(r.reward);
      if (rewards == Rewards::per_slot_distinct) per_slot += Eigen::Array<double, N, 1>::LinSpaced(N, 0, N - 1);
      agent.observe(s, a, r.reward, per_slot, env.observation(), r);
    }
    if (agent.updates() > updates) {
      const auto stats = agent.take_episode_stats();
      t.losses.push_back(stats.mean_loss);
    }
    s = (r.done || r.truncated) ? env.reset(++episode) : env.observation();
  }
  const auto params = agent.network().parameters();
  t.parameters.assign(params.begin(), params.end());
  return t;
}

}  // namespace

TEST_CASE_TEMPLATE("the same seed gives bit-identical actions, losses and weights", Agent,
                   SmallDQN, SmallDoubleDQN, SmallDuelingDQN, SmallD3QN) {
  const Trace a = run<Agent>(5, 250);
  const Trace b = run<Agent>(5, 250);
  REQUIRE(a.losses.size() > 50);
  CHECK(a == b);
  const Trace c = run<Agent>(6, 250);
  CHECK_FALSE(a.parameters == c.parameters);
}

TEST_CASE_TEMPLATE("per-slot rewards: the shared reward in every slot trains exactly as observe()", Agent,
                   SmallDQN, SmallD3QN) {
  const Trace shared = run<Agent>(5, 250);
  CHECK(run<Agent>(5, 250, Rewards::per_slot_equal) == shared);
  // Different per-slot rewards reach the targets: same actions until the first update,
  // then other weights.
  const Trace distinct = run<Agent>(5, 250, Rewards::per_slot_distinct);
  CHECK_FALSE(distinct.parameters == shared.parameters);
  CHECK_FALSE(distinct.losses == shared.losses);
}

TEST_CASE("the schedule: random phase, first update at replay_start_size, every k steps") {
  grl::AgentParameters p = fast_parameters(2);
  p.random_steps = 30;
  p.replay_start_size = 25;
  p.update_interval = 4;
  p.epsilon_start = 0.5;
  p.epsilon_end = 0.1;
  p.epsilon_decay_steps = 40;
  SmallDQN agent(p);
  Env env;
  // Checked at every stage of the library's episode loop, over episodes until step 100.
  struct Schedule {
    SmallDQN& agent;
    int t = 0;
    std::int64_t expected_updates = 0;
    void after_reset(const Env::observation_type&) { check_epsilon(); }
    void after_observe() {
      ++t;
      // Transitions in the replay = t; updates at steps that are multiples of 4 once ≥ 25.
      if (t >= 25 && t % 4 == 0) ++expected_updates;
      CHECK(agent.updates() == expected_updates);
      CHECK(agent.steps() == t);
      check_epsilon();
    }
    void check_epsilon() const {  // ε the next act() uses, at agent step t
      CHECK(agent.epsilon() == doctest::Approx(t < 30 ? 1.0 : std::max(0.1, 0.5 - 0.01 * (t - 30))));
    }
  } schedule{agent};
  for (std::uint64_t e = 1; schedule.t < 100; ++e) grl::run_episode(agent, env, e, true, grl::RewardSignal::shared, schedule);
  CHECK(agent.steps() == schedule.t);
}

TEST_CASE("greedy act does not touch the random stream or the counters") {
  SmallD3QN a(fast_parameters(4)), b(fast_parameters(4));
  Env env;
  const auto s = env.reset(3);
  for (int i = 0; i < 10; ++i) CHECK((a.act(s, false) == b.act(s, false)).all());
  a.act(s, false);
  // a did one more greedy act: the exploring actions still agree.
  for (int i = 0; i < 10; ++i) CHECK((a.act(s) == b.act(s)).all());
  CHECK(a.steps() == 0);
}

TEST_CASE_TEMPLATE("head shapes, dueling aggregation and output masking, seen through the agent",
                   Agent, SmallDQN, SmallDuelingDQN) {
  Agent agent(fast_parameters(1));
  constexpr bool dueling = std::is_same_v<typename Agent::network_type::head_type, grl::DuelingHead<3>>;
  // The head is last in the flat parameters: W (32 x outputs) row-major, then b (outputs);
  // plain: outputs = 3 (Q), dueling: 1 + 3 (V, then the advantages).
  constexpr int outputs = dueling ? 4 : 3;
  auto params = agent.network().parameters();
  auto head = params.last(32 * outputs + outputs);
  std::fill(head.begin(), head.end(), 0.0f);  // W = 0: the head ignores its input
  const std::array<float, 4> bias{2.0f, 1.0f, 4.0f, -2.0f};
  std::copy(bias.begin(), bias.begin() + outputs, head.end() - outputs);
  Env env;
  const auto s = env.reset(9);
  const auto& q = agent.q_values(s);
  CHECK(q.cols() == 3);
  for (int n = 0; n < N; ++n) {
    if (s.mask(n) == 0) {
      CHECK(q.row(n).isZero());  // HVs and empty slots: masked
      continue;
    }
    if (dueling) {
      // Q = V + A − mean(A) with V = 2, A = (1, 4, −2), mean 1.
      CHECK(q(n, 0) == doctest::Approx(2.0));
      CHECK(q(n, 1) == doctest::Approx(5.0));
      CHECK(q(n, 2) == doctest::Approx(-1.0));
    } else {
      CHECK(q(n, 0) == doctest::Approx(2.0));
      CHECK(q(n, 1) == doctest::Approx(1.0));
      CHECK(q(n, 2) == doctest::Approx(4.0));
    }
  }
  const auto a = agent.act(s, false);
  for (int n = 0; n < N; ++n) CHECK(a(n) == (s.mask(n) ? (dueling ? 1 : 2) : 1));
  const auto stats = agent.take_episode_stats();
  CHECK(stats.average_q == doctest::Approx(dueling ? 5.0 : 4.0));
  CHECK(std::isnan(stats.mean_loss));
}

TEST_CASE("episode statistics: mean loss of the updates, average Q, steps and reward") {
  SmallDoubleDQN agent(fast_parameters(2));
  Env env;
  std::uint64_t e = 1;
  while (agent.steps() < 400) run_episode(agent, env, e++, true);
  agent.take_episode_stats();
  const double ret = run_episode(agent, env, 777, true);
  const auto stats = agent.take_episode_stats();
  CHECK(stats.total_reward == doctest::Approx(ret));
  CHECK(stats.steps == env.steps());
  CHECK(stats.updates == stats.steps);  // update_interval 1
  CHECK(std::isfinite(stats.mean_loss));
  CHECK(stats.mean_loss >= 0.0);
  CHECK(std::isfinite(stats.average_q));
  const auto empty = agent.take_episode_stats();
  CHECK(empty.steps == 0);
  CHECK(std::isnan(empty.average_q));
}

TEST_CASE("invalid parameters are rejected with the field and value") {
  auto with = [](auto change) {
    grl::AgentParameters p = fast_parameters(1);
    change(p);
    return p;
  };
  CHECK_THROWS_WITH_AS(SmallDQN(with([](auto& p) { p.batch_size = 0; })), doctest::Contains("batch_size = 0"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(SmallDQN(with([](auto& p) { p.gamma = 1.5; })), doctest::Contains("gamma = 1.5"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(SmallDQN(with([](auto& p) { p.target_update_tau = 0; })),
                       doctest::Contains("target_update_tau = 0"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(SmallDQN(with([](auto& p) { p.update_interval = 0; })),
                       doctest::Contains("update_interval = 0"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(SmallDQN(with([](auto& p) { p.epsilon_start = 2; })),
                       doctest::Contains("epsilon = 2"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(SmallDQN(with([](auto& p) { p.learning_rate = -1; })), doctest::Contains("learning_rate = -1"),
                       std::invalid_argument);
}

TEST_CASE("the reference aliases: N = 40, F = 8, A = 3 and the four combinations") {
  static_assert(grl::dqn::num_nodes == 40 && grl::dqn::num_features == 8 && grl::dqn::num_actions == 3);
  static_assert(std::is_same_v<grl::double_dqn::target_rule, grl::DoubleTarget>);
  static_assert(std::is_same_v<grl::dueling_dqn::network_type::head_type, grl::DuelingHead<3>>);
  static_assert(std::is_same_v<grl::d3qn, grl::D3QN>);
  static_assert(std::is_same_v<grl::D3QN::target_rule, grl::DoubleTarget> &&
                std::is_same_v<grl::D3QN::network_type::head_type, grl::DuelingHead<3>>);
  grl::AgentParameters p;
  p.replay_capacity = 1000;
  grl::d3qn agent(p);
  grl::GraphObservation<40, 8> s;
  s.mask(35) = 1;
  s.adjacency(35, 35) = 1;
  const auto a = agent.act(s);
  CHECK(a(35) >= 0);
  CHECK(a(35) < 3);
  CHECK(agent.shape_signature().find("GraphQNetwork<N=40,F=8,A=3>") == 0);
}

TEST_CASE("target sync: soft θ' ← τθ + (1−τ)θ' every M steps, a copy for τ = 1") {
  grl::AgentParameters p = fast_parameters(8);
  p.random_steps = 5;
  p.replay_start_size = 5;
  p.target_update_interval = 7;
  p.target_update_tau = 0.25;
  SmallDQN agent(p);
  auto online = agent.network().parameters();
  auto target = agent.target_network().parameters();
  REQUIRE(std::equal(online.begin(), online.end(), target.begin()));  // starts as a copy
  Env env;
  auto s = env.reset(1);
  for (int t = 1; t <= 14; ++t) {
    const std::vector<float> before(target.begin(), target.end());
    const auto a = agent.act(s);
    const auto r = env.step(a);
    agent.observe(s, a, r.reward, env.observation(), r);
    s = (r.done || r.truncated) ? env.reset(t + 1) : env.observation();
    if (t % 7 != 0) {
      CHECK(std::equal(before.begin(), before.end(), target.begin()));  // untouched between syncs
      continue;
    }
    for (std::size_t i = 0; i < target.size(); i += 97) {
      CHECK(target[i] == doctest::Approx(0.25f * online[i] + 0.75f * before[i]).epsilon(1e-6));
    }
  }
  CHECK_FALSE(std::equal(online.begin(), online.end(), target.begin()));  // soft: still apart
  grl::AgentParameters hard = p;
  hard.target_update_tau = 1.0;
  hard.target_update_interval = 1000;
  SmallDQN copy_agent(hard);
  Env env2;
  for (std::uint64_t e = 1; copy_agent.updates() < 5; ++e) run_episode(copy_agent, env2, e, true);
  auto o = copy_agent.network().parameters();
  auto t = copy_agent.target_network().parameters();
  CHECK_FALSE(std::equal(o.begin(), o.end(), t.begin()));  // trained, not yet synced
  copy_agent.sync_target();
  CHECK(std::equal(o.begin(), o.end(), t.begin()));
}

namespace {
struct CsrArchitecture : grl::ReferenceArchitecture {
  using graph_conv = grl::GraphConv<32, grl::ReLU, grl::NoBias, grl::SparseAggregation>;
};
using CsrD3QN = grl::Agent<grl::GraphQNetwork<N, 8, 3, float, grl::DuelingHead<3>, CsrArchitecture>, grl::DoubleTarget>;
}  // namespace

TEST_CASE("an agent whose graph convolution reads CSR batches acts and learns as the dense one") {
  const grl::AgentParameters p = fast_parameters(4);
  SmallD3QN dense(p);
  CsrD3QN sparse(p);  // same seed: same initial weights
  Env env;
  for (std::uint64_t e = 1; e <= 3; ++e) {
    const auto& s = env.reset(e);
    const auto& qd = dense.q_values(s);
    const auto& qs = sparse.q_values(s);
    for (Eigen::Index r = 0; r < qd.rows(); ++r)
      for (Eigen::Index a = 0; a < 3; ++a) CHECK(qs(r, a) == doctest::Approx(qd(r, a)).epsilon(1e-5));
  }
  for (std::uint64_t e = 1; sparse.updates() < 50; ++e) run_episode(sparse, env, e, true);
  const auto params = sparse.network().parameters();
  CHECK(std::all_of(params.begin(), params.end(), [](float x) { return std::isfinite(x); }));
}
