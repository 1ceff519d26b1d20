// Exploration: the random phase is uniform over all three actions (the reference sampled
// two), then ε-greedy constant or linear, joint (whole vector) or per agent; masked slots
// are never touched.

#include <grl/rl/exploration.hpp>

#include <doctest/doctest.h>

#include <array>

namespace {

constexpr int N = 6;
using Mask = Eigen::Array<std::uint8_t, N, 1>;

grl::AgentParameters params(grl::ExplorationMode mode, double eps_start, double eps_end, int decay) {
  grl::AgentParameters p;
  p.random_steps = 100;
  p.epsilon_start = eps_start;
  p.epsilon_end = eps_end;
  p.epsilon_decay_steps = decay;
  p.exploration = mode;
  return p;
}

const Mask mask = (Mask() << 0, 1, 1, 1, 1, 0).finished();

}  // namespace

TEST_CASE("the random phase draws every present slot uniformly from all three actions") {
  const grl::Exploration ex(params(grl::ExplorationMode::joint, 0.3, 0.3, 0));
  grl::Rng rng(1);
  std::array<int, 3> counts{};
  for (int t = 0; t < 3000; ++t) {
    grl::ActionVector<N> a = grl::ActionVector<N>::Constant(7);  // 7: "greedy" marker
    ex.apply(t % 100, 3, mask, rng, a);
    CHECK(a(0) == 7);  // masked slots untouched
    CHECK(a(5) == 7);
    for (int n = 1; n <= 4; ++n) {
      REQUIRE(a(n) >= 0);
      REQUIRE(a(n) < 3);
      ++counts[static_cast<std::size_t>(a(n))];
    }
  }
  for (int c : counts) {  // 12000 draws: 4000 expected each, sd ≈ 52
    CHECK(c > 3700);
    CHECK(c < 4300);
  }
}

TEST_CASE("ε: 1 in the random phase, then linear from start to end, then constant") {
  const grl::Exploration ex(params(grl::ExplorationMode::joint, 0.5, 0.1, 40));
  CHECK(ex.epsilon(0) == 1.0);
  CHECK(ex.epsilon(99) == 1.0);
  CHECK(ex.epsilon(100) == doctest::Approx(0.5));
  CHECK(ex.epsilon(120) == doctest::Approx(0.3));
  CHECK(ex.epsilon(140) == doctest::Approx(0.1));
  CHECK(ex.epsilon(10'000) == doctest::Approx(0.1));
  const grl::Exploration constant(params(grl::ExplorationMode::joint, 0.3, 0.3, 0));
  CHECK(constant.epsilon(100) == 0.3);
  CHECK(constant.epsilon(5000) == 0.3);
}

TEST_CASE("joint ε-greedy randomises the whole vector or nothing") {
  const grl::Exploration ex(params(grl::ExplorationMode::joint, 0.5, 0.5, 0));
  grl::Rng rng(2);
  int untouched = 0;
  for (int t = 0; t < 4000; ++t) {
    grl::ActionVector<N> a = grl::ActionVector<N>::Constant(7);
    ex.apply(100 + t, 3, mask, rng, a);
    const int changed = (a.segment(1, 4) != 7).count();
    CHECK((changed == 0 || changed == 4));
    untouched += changed == 0;
  }
  CHECK(untouched > 1850);  // 1 − ε = half of the steps keep the greedy vector
  CHECK(untouched < 2150);
}

TEST_CASE("per-agent ε-greedy: each present slot draws its own coin") {
  const grl::Exploration ex(params(grl::ExplorationMode::per_agent, 0.25, 0.25, 0));
  grl::Rng rng(3);
  int changed_slots = 0;
  int mixed_vectors = 0;
  for (int t = 0; t < 4000; ++t) {
    grl::ActionVector<N> a = grl::ActionVector<N>::Constant(7);
    ex.apply(100 + t, 3, mask, rng, a);
    const int changed = (a.segment(1, 4) != 7).count();
    changed_slots += changed;
    mixed_vectors += changed > 0 && changed < 4;
    CHECK(a(0) == 7);
  }
  CHECK(changed_slots > 3700);  // 16000 slot draws × ε = 4000 expected
  CHECK(changed_slots < 4300);
  CHECK(mixed_vectors > 1000);  // impossible with joint exploration
}

TEST_CASE("ε outside [0, 1] or negative step counts are rejected with the value") {
  CHECK_THROWS_WITH_AS(grl::Exploration(params(grl::ExplorationMode::joint, 1.5, 0.1, 0)),
                       doctest::Contains("epsilon = 1.5"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(grl::Exploration(params(grl::ExplorationMode::joint, 0.5, 0.1, -3)),
                       doctest::Contains("epsilon_decay_steps = -3"), std::invalid_argument);
}
