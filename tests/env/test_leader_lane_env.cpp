// The SUMO-free "follow the leader" environment: protocol, graph invariants, the optimal
// return reached by the oracle, the random baseline, exits, truncation and determinism.

#include <grl/env/leader_lane_env.hpp>

#include <doctest/doctest.h>

namespace {

using Env = grl::LeaderLaneEnv<4, 4>;
static_assert(grl::GraphEnvironment<Env>);
static_assert(Env::num_nodes == 8 && Env::num_features == 8 && Env::num_actions == 3);

void check_invariants(const Env::observation_type& o) {
  for (int i = 0; i < Env::num_nodes; ++i) {
    for (int j = 0; j < Env::num_nodes; ++j) CHECK(o.adjacency(i, j) == o.adjacency(j, i));
  }
  for (int h = 0; h < Env::num_hv; ++h) {
    CHECK(o.mask(h) == 0);  // HVs never act
    CHECK(o.adjacency(h, h) == 1);
    CHECK(o.features.row(h).segment(2, 3).sum() == 1.0f);  // one lane
  }
  for (int k = 0; k < Env::num_av; ++k) {
    const int slot = Env::num_hv + k;
    if (o.mask(slot) == 0) {
      CHECK(o.features.row(slot).isZero());
      CHECK(o.adjacency.row(slot).cast<int>().sum() == 0);
      continue;
    }
    CHECK(o.adjacency(slot, slot) == 1);
    CHECK(o.adjacency.row(slot).head(Env::num_hv).cast<int>().sum() == 1);  // one leader
    CHECK(o.adjacency.row(slot).tail(Env::num_av).cast<int>().sum() == 1);  // no AV edges
    // Every AV looks the same: only the edge tells the leader's lane.
    Eigen::Matrix<float, 1, 8> av;
    av << 1, 0, 0, 0, 0, 1, 0, 0;
    CHECK(o.features.row(slot) == av);
  }
}

}  // namespace

TEST_CASE("the oracle earns 1 per step and exactly the optimal return") {
  Env env;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    env.reset(seed);
    const double optimal = env.optimal_return();
    CHECK(optimal >= 5.0);
    CHECK(optimal <= 10.0);
    double total = 0;
    grl::StepResult r;
    int steps = 0;
    do {
      check_invariants(env.observation());
      r = env.step(env.oracle_actions());
      CHECK(r.reward == 1.0);
      total += r.reward;
      ++steps;
    } while (!r.done);
    CHECK(total == optimal);
    CHECK(steps == env.steps());
    CHECK_FALSE(r.truncated);
    CHECK(env.observation().mask.cast<int>().sum() == 0);  // every AV has left
  }
}

TEST_CASE("without the graph an agent is at chance: a constant policy earns about a third") {
  Env env;
  double total = 0, optimal = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    env.reset(seed);
    optimal += env.optimal_return();
    grl::StepResult r;
    do {
      r = env.step(Env::actions_type::Constant(2));
      total += r.reward;
    } while (!r.done);
  }
  CHECK(total / optimal > 0.28);
  CHECK(total / optimal < 0.39);
}

TEST_CASE("the shared reward is the fraction of present AVs that follow their leader") {
  Env env;
  // Find an episode with at least two AVs, then get exactly one of them wrong.
  for (std::uint64_t seed = 1;; ++seed) {
    env.reset(seed);
    if (env.observation().mask.cast<int>().sum() >= 2) break;
  }
  const auto& o = env.observation();
  const int present = o.mask.cast<int>().sum();
  auto a = env.oracle_actions();
  for (int n = 0; n < Env::num_nodes; ++n) {
    if (o.mask(n) != 0) {
      a(n) = (a(n) + 1) % 3;
      break;
    }
  }
  CHECK(env.step(a).reward == doctest::Approx(static_cast<double>(present - 1) / present));
}

TEST_CASE("AVs leave after their stay, an AV that left is an empty slot") {
  Env env(grl::LeaderLaneOptions{1, 6, 0});
  bool saw_exit_midway = false;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    auto before = env.reset(seed).mask;
    grl::StepResult r;
    do {
      r = env.step(env.oracle_actions());
      const auto& after = env.observation().mask;
      CHECK(((after == 0) || (before == 1)).all());  // nobody enters mid-episode
      if (!r.done && (after < before).any()) saw_exit_midway = true;
      check_invariants(env.observation());
      before = after;
    } while (!r.done);
  }
  CHECK(saw_exit_midway);
}

TEST_CASE("a horizon truncates without ending: truncated, not done") {
  Env env(grl::LeaderLaneOptions{8, 10, 3});
  env.reset(5);
  CHECK(env.optimal_return() == 3.0);
  CHECK_FALSE(env.step(env.oracle_actions()).truncated);
  CHECK_FALSE(env.step(env.oracle_actions()).truncated);
  const auto r = env.step(env.oracle_actions());
  CHECK(r.truncated);
  CHECK_FALSE(r.done);
  CHECK(env.observation().mask.cast<int>().sum() > 0);  // the AVs are still there
}

TEST_CASE("the same seed gives the same episode, another seed another one") {
  Env a, b;
  CHECK(a.reset(17) == b.reset(17));
  for (int t = 0; t < 4; ++t) {
    CHECK(a.step(Env::actions_type::Ones()).reward == b.step(Env::actions_type::Ones()).reward);
    CHECK(a.observation() == b.observation());
  }
  const auto first = a.reset(17);
  CHECK_FALSE(first == b.reset(18));
}

TEST_CASE("bad options and actions are rejected with the value") {
  CHECK_THROWS_WITH_AS(Env(grl::LeaderLaneOptions{0, 4, 0}), doctest::Contains("[0, 4]"),
                       std::invalid_argument);
  CHECK_THROWS_AS(Env(grl::LeaderLaneOptions{5, 4, 0}), std::invalid_argument);
  CHECK_THROWS_AS(Env(grl::LeaderLaneOptions{1, 4, -1}), std::invalid_argument);
  Env env;
  env.reset(1);
  CHECK_THROWS_WITH_AS(env.step(Env::actions_type::Constant(3)), doctest::Contains("action 3"),
                       std::invalid_argument);
  while (!env.step(env.oracle_actions()).done) {
  }
  CHECK_THROWS_AS(env.step(env.oracle_actions()), std::logic_error);
}
