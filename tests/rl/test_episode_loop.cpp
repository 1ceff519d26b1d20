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

struct Recorder {
  std::vector<std::string> stages;
  void after_reset(const Env::observation_type&) { stages.push_back("reset"); }
  void after_act(const Env::actions_type&) { stages.push_back("act"); }
  void after_step(const grl::StepResult&) { stages.push_back("step"); }
  void after_observe() { stages.push_back("observe"); }
};

}  // namespace

static_assert(grl::Policy<SmallD3QN, Env> && grl::Policy<AlwaysRight, Env>);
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
