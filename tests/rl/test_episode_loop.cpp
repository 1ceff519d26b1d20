// grl::run_episode: the one act/step/observe loop. What it returns, what a hook sees, which
// reward a learning policy observes, and which types are policies.

#include "agent_test_util.hpp"

#include <grl/rl/episode.hpp>

#include <doctest/doctest.h>

#include <string>
#include <vector>

using namespace grl_test;

namespace {

/// Steers every AV right and counts what it was shown: a rule-based policy.
struct AlwaysRight {
  int observed = 0;
  Env::actions_type act(const Env::observation_type& s, bool /*explore*/) {
    Env::actions_type a = Env::actions_type::Ones();
    for (int n = 0; n < N; ++n)
      if (s.mask(n) != 0) a(n) = 2;
    return a;
  }
  void observe(const Env::observation_type&, const Env::actions_type&, double, const Env::observation_type&,
               const grl::StepResult&) {
    ++observed;
  }
};

/// LeaderLaneEnv with a per-slot split of the reward: slot n gets reward + n.
struct SplitEnv : Env {
  Eigen::Array<double, N, 1> split;
  const grl::StepResult& last() const { return last_; }
  grl::StepResult step(const actions_type& a) {
    last_ = Env::step(a);
    split = Eigen::Array<double, N, 1>::Constant(last_.reward) + Eigen::Array<double, N, 1>::LinSpaced(N, 0, N - 1);
    return last_;
  }
  const Eigen::Array<double, N, 1>& agent_rewards() const { return split; }

 private:
  grl::StepResult last_;
};

/// Acts like AlwaysRight and cannot learn: it has no observe at all.
struct ActOnly {
  Env::actions_type act(const Env::observation_type& s, bool explore) { return AlwaysRight{}.act(s, explore); }
};

struct Recorder {
  std::vector<std::string> stages;
  void after_reset(const Env::observation_type&) { stages.push_back("reset"); }
  void after_act(const Env::actions_type&) { stages.push_back("act"); }
  void after_step(const grl::StepResult&) { stages.push_back("step"); }
  void after_observe() { stages.push_back("observe"); }
};

}  // namespace

static_assert(grl::Policy<SmallD3QN, Env> && grl::Policy<AlwaysRight, Env>);
static_assert(grl::ActingPolicy<ActOnly, Env> && !grl::Policy<ActOnly, Env>);
static_assert(!grl::Policy<int, Env>);
static_assert(grl::AgentRewardPolicy<SmallDQN, SplitEnv> && !grl::AgentRewardPolicy<AlwaysRight, SplitEnv>);
static_assert(!grl::AgentRewardEnvironment<Env> && grl::AgentRewardEnvironment<SplitEnv>);

TEST_CASE("the summary is the episode's steps, summed reward and how it ended") {
  Env env;
  AlwaysRight rule;
  const grl::EpisodeSummary e = grl::run_episode(rule, env, 11, true);
  // The same episode by hand.
  Env again;
  auto s = again.reset(11);
  double total = 0;
  std::int64_t steps = 0;
  grl::StepResult r;
  do {
    r = again.step(rule.act(s, true));
    total += r.reward;
    ++steps;
    s = again.observation();
  } while (!r.done && !r.truncated);
  CHECK(e.steps == steps);
  CHECK(e.total_reward == total);
  CHECK(e.done == r.done);
  CHECK(e.truncated == r.truncated);
  CHECK(rule.observed == steps);
}

TEST_CASE("greedy episodes observe nothing, the hook sees every stage in order") {
  Env env;
  AlwaysRight rule;
  Recorder greedy;
  const auto e = grl::run_episode(rule, env, 3, false, grl::RewardSignal::shared, greedy);
  CHECK(rule.observed == 0);
  REQUIRE(greedy.stages.size() == 1 + 2 * static_cast<std::size_t>(e.steps));
  CHECK(greedy.stages[0] == "reset");
  CHECK(greedy.stages[1] == "act");
  CHECK(greedy.stages[2] == "step");
  Recorder learning;
  grl::run_episode(rule, env, 3, true, grl::RewardSignal::shared, learning);
  REQUIRE(learning.stages.size() == 1 + 3 * static_cast<std::size_t>(e.steps));
  CHECK(learning.stages[3] == "observe");
  CHECK(learning.stages[4] == "act");
}

TEST_CASE("per-agent rewards reach the agent's per-slot observe, the shared signal ignores them") {
  const grl::AgentParameters p = fast_parameters(6);
  SmallDQN per_slot(p), by_hand(p), shared(p), shared_by_hand(p);
  SplitEnv e1, e2, e3, e4;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    grl::run_episode(per_slot, e1, seed, true, grl::RewardSignal::per_agent);
    grl::run_episode(shared, e3, seed, true, grl::RewardSignal::shared);
    // The same two loops by hand.
    auto s = e2.reset(seed);
    for (;;) {
      const auto a = by_hand.act(s, true);
      const auto r = e2.step(a);
      by_hand.observe(s, a, r.reward, e2.agent_rewards(), e2.observation(), r);
      if (r.done || r.truncated) break;
      s = e2.observation();
    }
    s = e4.reset(seed);
    for (;;) {
      const auto a = shared_by_hand.act(s, true);
      const auto r = e4.step(a);
      shared_by_hand.observe(s, a, r.reward, e4.observation(), r);
      if (r.done || r.truncated) break;
      s = e4.observation();
    }
  }
  REQUIRE(per_slot.updates() > 0);
  const auto w = per_slot.network().parameters(), w_hand = by_hand.network().parameters();
  CHECK(std::equal(w.begin(), w.end(), w_hand.begin()));
  const auto v = shared.network().parameters(), v_hand = shared_by_hand.network().parameters();
  CHECK(std::equal(v.begin(), v.end(), v_hand.begin()));
  CHECK_FALSE(std::equal(w.begin(), w.end(), v.begin()));  // the split did reach the targets
}

TEST_CASE("asking for per-agent rewards where there are none is an error before the episode") {
  Env env;
  AlwaysRight rule;
  CHECK_THROWS_WITH_AS(grl::run_episode(rule, env, 1, true, grl::RewardSignal::per_agent),
                       doctest::Contains("agent_rewards()"), std::invalid_argument);
  CHECK(rule.observed == 0);
}

TEST_CASE("greedy_episode needs only act and runs the greedy episode run_episode runs") {
  Env env;
  ActOnly act_only;
  Recorder hook;
  const grl::EpisodeSummary g = grl::greedy_episode(act_only, env, 5, hook);
  AlwaysRight rule;
  const grl::EpisodeSummary r = grl::run_episode(rule, env, 5, false);
  CHECK(g.steps == r.steps);
  CHECK(g.total_reward == r.total_reward);
  CHECK(g.done == r.done);
  CHECK(hook.stages.size() == 1 + 2 * static_cast<std::size_t>(g.steps));  // no observe stage
}

TEST_CASE("an agent's greedy episode acts without exploring and learns nothing") {
  const grl::AgentParameters p = fast_parameters(9);
  SmallDQN agent(p), same(p);
  Env e1, e2;
  const auto a = grl::greedy_episode(agent, e1, 4);
  const auto b = grl::run_episode(same, e2, 4, false);
  CHECK(a.total_reward == b.total_reward);
  CHECK(agent.steps() == 0);  // observe counts steps: none observed
  const auto w = agent.network().parameters(), w0 = same.network().parameters();
  CHECK(std::equal(w.begin(), w.end(), w0.begin()));
  // learning_episode is run_episode(learn = true): the same updates, the same weights.
  SmallDQN learner(p), runner(p);
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    grl::learning_episode(learner, e1, seed);
    grl::run_episode(runner, e2, seed, true);
  }
  REQUIRE(learner.updates() > 0);
  const auto l = learner.network().parameters(), r = runner.network().parameters();
  CHECK(std::equal(l.begin(), l.end(), r.begin()));
}
