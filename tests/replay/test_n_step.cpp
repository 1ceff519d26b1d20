// n-step returns formed by the replay and the targets built on them, against values worked
// out by hand on short trajectories: an AV that leaves (and a new AV in its slot later), a
// terminal step, a truncated episode and one still running; per-slot and team rewards; the
// plain and the double target rule; and walks through a ring that has wrapped.

#include <grl/replay/replay_buffer.hpp>
#include <grl/rl/targets.hpp>

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <vector>

namespace {

// Three slots: 0 an HV (never an agent), 1 and 2 AVs.
constexpr int N = 3;
constexpr int F = 2;
using Obs = grl::GraphObservation<N, F, float>;
using Buffer = grl::ReplayBuffer<N, F, float>;
using Sample = grl::ReplaySample<N, F, float>;
using Actions = grl::ActionVector<N>;
using SlotRewards = Eigen::Array<double, N, 1>;

/// A state whose feature is `tag` (so states are told apart), with the AV slots `av1`, `av2`.
Obs state(float tag, bool av1, bool av2) {
  Obs s;
  s.features.setConstant(tag);
  s.mask(0) = 0;
  s.mask(1) = av1 ? 1 : 0;
  s.mask(2) = av2 ? 1 : 0;
  for (int n = 0; n < N; ++n) s.adjacency(n, n) = 1;
  return s;
}

/// The trajectories of the hand computations (γ = 0.5, n = 3):
///   A, positions 0..5, per-slot rewards: slot 1 present throughout with rewards 1, 2, 4, 8,
///     16; slot 2 present in a0..a2 (rewards 10, 20, 40), gone in a3 (its AV left; the 99
///     stored for it is never read), a new AV in a4 and a5 (reward 80); step 4 is terminal.
///   B, positions 6..8, one team reward per step (3, 5), both AVs present; truncated at b2.
///   C, positions 9..10, still running: one step, team reward 7, slot 1 only.
struct Trajectories {
  Buffer buffer{32};
  std::vector<Obs> a, b, c;
  Trajectories() {
    a = {state(0, true, true), state(1, true, true), state(2, true, true),
         state(3, true, false), state(4, true, true), state(5, true, true)};
    const std::array<double, 5> r1{1, 2, 4, 8, 16}, r2{10, 20, 40, 99, 80};
    for (int t = 0; t < 5; ++t) {
      SlotRewards r(-1000.0, r1[static_cast<std::size_t>(t)], r2[static_cast<std::size_t>(t)]);  // slot 0 never read
      buffer.push(a[t], Actions::Ones(), r.sum(), r, a[t + 1], t == 4, false);
    }
    b = {state(10, true, true), state(11, true, true), state(12, true, true)};
    buffer.push(b[0], Actions::Ones(), 3.0, b[1], false, false);
    buffer.push(b[1], Actions::Ones(), 5.0, b[2], false, true);
    c = {state(20, true, false), state(21, true, false)};
    buffer.push(c[0], Actions::Ones(), 7.0, c[1], false, false);
  }
};

/// One row of `out` per position, with n-step returns.
Sample load(const Buffer& buffer, const std::vector<std::int64_t>& positions, int n, double gamma) {
  Sample out(static_cast<int>(positions.size()));
  for (std::size_t i = 0; i < positions.size(); ++i) {
    buffer.load_sample(positions[i], out, static_cast<int>(i), grl::NStep{n, gamma});
  }
  return out;
}

using Row = std::array<float, N>;
Row returns(const Sample& s, int i) {
  return {s.agent_rewards[static_cast<std::size_t>(i)](0), s.agent_rewards[static_cast<std::size_t>(i)](1),
          s.agent_rewards[static_cast<std::size_t>(i)](2)};
}
std::array<int, N> steps(const Sample& s, int i) {
  const auto& m = s.bootstrap_steps[static_cast<std::size_t>(i)];
  return {m[0], m[1], m[2]};
}

/// The flat arrays of a TdBatch built from a sample, as the agent builds them: the discount
/// of a slot bootstrapping over m steps is γ^m, 0 when it does not bootstrap.
struct Td {
  std::vector<std::int32_t> actions;
  std::vector<float> rewards, agent_rewards, discounts;
  std::vector<std::uint8_t> done, mask, next_mask;
  grl::TdBatch<float> batch;

  Td(const Sample& s, double gamma) {
    for (int i = 0; i < s.size(); ++i) {
      const auto g = static_cast<std::size_t>(i);
      for (int n = 0; n < N; ++n) {
        actions.push_back(s.actions[g](n));
        mask.push_back(s.states[g].mask(n));
        next_mask.push_back(s.next_states[g].mask(n));
        agent_rewards.push_back(s.agent_rewards[g](n));
        const int m = s.bootstrap_steps[g][static_cast<std::size_t>(n)];
        discounts.push_back(m == 0 ? 0.0f : static_cast<float>(std::pow(gamma, m)));
      }
      rewards.push_back(s.rewards[g]);
      done.push_back(s.done[g]);
    }
    batch.graphs = s.size();
    batch.nodes = N;
    batch.actions = actions;
    batch.rewards = rewards;
    batch.agent_rewards = agent_rewards;
    batch.done = done;
    batch.mask = mask;
    batch.next_mask = next_mask;
    batch.gamma = static_cast<float>(gamma);
    batch.discounts = discounts;
  }
};

}  // namespace

TEST_CASE("n-step returns by hand: an exit, a new AV in the slot, a terminal step") {
  Trajectories t;
  REQUIRE(t.buffer.stored_states() == 11);
  const Sample s = load(t.buffer, {0, 1, 2, 3, 4}, 3, 0.5);
  // a0: slot 1 over three steps 1 + 2/2 + 4/4 = 3, bootstrapping from a3 with γ³; slot 2's
  // AV leaves in a3: 10 + 20/2 + 40/4 = 30 and no bootstrap.
  CHECK(returns(s, 0)[1] == 3.0f);
  CHECK(returns(s, 0)[2] == 30.0f);
  CHECK(steps(s, 0) == std::array<int, N>{0, 3, 0});
  CHECK(s.next_states[0] == t.a[3]);
  CHECK(s.done[0] == 0);
  // a1: 2 + 4/2 + 8/4 = 6 from a4; slot 2: 20 + 40/2 = 40, and still no bootstrap although
  // another AV occupies slot 2 in a4.
  CHECK(returns(s, 1)[1] == 6.0f);
  CHECK(returns(s, 1)[2] == 40.0f);
  CHECK(steps(s, 1) == std::array<int, N>{0, 3, 0});
  CHECK(s.next_states[1] == t.a[4]);
  CHECK(s.next_states[1].mask(2) == 1);
  // a2: the walk meets the terminal step 4: 4 + 8/2 + 16/4 = 12, no bootstrap; slot 2 as before.
  CHECK(returns(s, 2)[1] == 12.0f);
  CHECK(returns(s, 2)[2] == 40.0f);
  CHECK(steps(s, 2) == std::array<int, N>{0, 0, 0});
  CHECK(s.done[2] == 1);
  CHECK(s.next_states[2] == t.a[5]);
  // a3: 8 + 16/2 = 16, terminal; a4: 16 and the new AV's 80, terminal.
  CHECK(returns(s, 3)[1] == 16.0f);
  CHECK(s.done[3] == 1);
  CHECK(returns(s, 4)[1] == 16.0f);
  CHECK(returns(s, 4)[2] == 80.0f);
  CHECK(steps(s, 4) == std::array<int, N>{0, 0, 0});
  // The shared reward is discounted over the walk too: a0's is (−1000 + 1 + 10) + ... .
  CHECK(s.rewards[0] == static_cast<float>(-989.0 + 0.5 * (-1000 + 2 + 20) + 0.25 * (-1000 + 4 + 40)));
}

TEST_CASE("n-step returns by hand: truncation and a running episode bootstrap from their last state") {
  Trajectories t;
  const Sample s = load(t.buffer, {6, 7, 9}, 3, 0.5);
  // b0: the episode ends (truncated) at b2 after two steps: 3 + 5/2, bootstrap with γ².
  CHECK(returns(s, 0)[1] == 5.5f);  // a team reward: every present slot the same
  CHECK(returns(s, 0)[2] == 5.5f);
  CHECK(steps(s, 0) == std::array<int, N>{0, 2, 2});
  CHECK(s.next_states[0] == t.b[2]);
  CHECK(s.done[0] == 0);
  CHECK(returns(s, 1)[1] == 5.0f);
  CHECK(steps(s, 1) == std::array<int, N>{0, 1, 1});
  // c0: the newest state ends the walk (its successor is not stored yet).
  CHECK(returns(s, 2)[1] == 7.0f);
  CHECK(steps(s, 2) == std::array<int, N>{0, 1, 0});
  CHECK(s.next_states[2] == t.c[1]);
}

TEST_CASE("n = 1 is the stored one-step transition") {
  Trajectories t;
  for (std::int64_t p = 0; p < t.buffer.stored_states(); ++p) {
    if (!t.buffer.has_transition(p)) continue;
    CAPTURE(p);
    const Sample s = load(t.buffer, {p}, 1, 0.5);
    Obs st, next;
    Actions a;
    float r = 0;
    std::uint8_t done = 0;
    t.buffer.load(p, st, next, a, r, done);
    Buffer::agent_rewards_type per_slot;
    t.buffer.load_agent_rewards(p, per_slot);
    CHECK(s.states[0] == st);
    CHECK(s.next_states[0] == next);
    CHECK(s.rewards[0] == r);
    CHECK((s.agent_rewards[0] == per_slot).all());
    CHECK(s.done[0] == done);
    for (int n = 0; n < N; ++n) CHECK(steps(s, 0)[static_cast<std::size_t>(n)] == (!done && st.mask(n) && next.mask(n) ? 1 : 0));
  }
}

TEST_CASE("n-step targets by hand, plain and double rules") {
  Trajectories t;
  const Sample s = load(t.buffer, {0, 1, 2, 6, 9}, 3, 0.5);
  Td td(s, 0.5);
  // Q'(s') and Q(s') rows, the same for every graph: slot 0 is an HV (never read).
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> q_target(15, 3), q_online(15, 3);
  for (int g = 0; g < 5; ++g) {
    q_target.middleRows(3 * g, 3) << 9, 9, 9,  //
        1, 6, 2,                             // slot 1: max 6; online argmax 2 → 2
        4, 0, 5;                             // slot 2: max 5; online argmax 0 → 4
    q_online.middleRows(3 * g, 3) << 0, 0, 0,  //
        0, 0, 1,                             //
        1, 0, 0;
  }
  std::vector<float> y(15);
  grl::compute_targets<grl::PlainTarget>(q_target, q_online, td.batch, std::span<float>(y));
  // a0: 3 + γ³·6, 30 (left); a1: 6 + γ³·6, 40 (left, a new AV later); a2: 12, 40 (terminal);
  // b0: 5.5 + γ²·6, 5.5 + γ²·5; c0: 7 + γ·6, slot 2 absent.
  CHECK(y == std::vector<float>{0, 3.75f, 30, 0, 6.75f, 40, 0, 12, 40, 0, 7, 6.75f, 0, 10, 0});
  grl::compute_targets<grl::DoubleTarget>(q_target, q_online, td.batch, std::span<float>(y));
  CHECK(y == std::vector<float>{0, 3.25f, 30, 0, 6.25f, 40, 0, 12, 40, 0, 6, 6.5f, 0, 8, 0});
  // Without the per-row discounts the same batch would use γ for every row: a0's slot 1
  // would read 3 + γ·6, which is why n-step needs them.
  td.batch.discounts = {};
  grl::compute_targets<grl::PlainTarget>(q_target, q_online, td.batch, std::span<float>(y));
  CHECK(y[1] == 6.0f);
  const std::vector<float> wrong_size(4);
  td.batch.discounts = wrong_size;
  CHECK_THROWS_WITH_AS(grl::compute_targets<grl::PlainTarget>(q_target, q_online, td.batch, std::span<float>(y)),
                       doctest::Contains("discounts 4"), std::invalid_argument);
}

TEST_CASE("walks through a wrapped ring stop at the newest state and at episode ends") {
  // Capacity 6: of 21 states only the newest six are stored; episode 1 is s0..s13 (done at
  // step 12 → s13), episode 2 s14..s20 still running. Rewards are 2^t.
  Buffer buffer(6, 4);
  std::vector<Obs> s;
  for (int k = 0; k <= 20; ++k) s.push_back(state(static_cast<float>(k), true, true));
  for (int k = 0; k < 13; ++k) buffer.push(s[k], Actions::Ones(), std::ldexp(1.0, k), s[k + 1], k == 12, false);
  for (int k = 14; k < 20; ++k) buffer.push(s[k], Actions::Ones(), std::ldexp(1.0, k), s[k + 1], false, false);
  // 13 + 1 + 7 = 21 states written: s15..s20 remain, s20 the newest.
  REQUIRE(buffer.stored_states() == 6);
  constexpr double gamma = 0.75;
  for (int n : {1, 2, 5, 100}) {
    for (int k = 15; k < 20; ++k) {
      CAPTURE(n);
      CAPTURE(k);
      const std::int64_t p = k % 6;
      REQUIRE(buffer.has_transition(p));
      const Sample out = load(buffer, {p}, n, gamma);
      const int m = std::min(n, 20 - k);
      double g = 0;
      for (int j = 0; j < m; ++j) g += std::pow(gamma, j) * std::ldexp(1.0, k + j);
      CHECK(out.rewards[0] == static_cast<float>(g));
      CHECK(out.next_states[0] == s[static_cast<std::size_t>(k + m)]);
      CHECK(steps(out, 0) == std::array<int, N>{0, m, m});
    }
  }
  // Overwriting the oldest stored state changes nothing for the walks from the others.
  buffer.push(s[20], Actions::Ones(), std::ldexp(1.0, 20), s[0], false, false);
  const Sample out = load(buffer, {16 % 6}, 100, gamma);
  CHECK(steps(out, 0)[1] == 5);  // s16 → s21 (stored as a copy of s0), the new newest
  CHECK(out.next_states[0] == s[0]);
  CHECK_THROWS_WITH_AS(load(buffer, {16 % 6}, 0, gamma), doctest::Contains("n = 0, expected 1..255"),
                       std::invalid_argument);
  CHECK_THROWS_AS(load(buffer, {21 % 6}, 1, gamma), std::out_of_range);  // the newest: no transition
}
