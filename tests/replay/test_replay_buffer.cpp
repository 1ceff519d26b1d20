// Replay buffer: round trip, bit-packing, next-state linkage, episode boundaries,
// wrap-around, chunked growth, sampling and the checkpoint dump.

#include <grl/replay/persist.hpp>
#include <grl/replay/replay_buffer.hpp>

#include <doctest/doctest.h>

#include <map>

namespace {

constexpr int N = 40;
constexpr int F = 8;
using Obs = grl::GraphObservation<N, F, float>;
using Buffer = grl::ReplayBuffer<N, F, float>;
using Actions = grl::ActionVector<N>;

/// A random but valid-looking observation: some slots present, symmetric edges among them.
Obs random_obs(grl::Rng& rng) {
  Obs o;
  for (int n = 0; n < N; ++n) {
    const bool present = rng.below(4) != 0;
    if (!present) continue;
    o.mask(n) = static_cast<std::uint8_t>(rng.below(2));
    for (int f = 0; f < F; ++f) o.features(n, f) = static_cast<float>(rng.uniform(-2.0, 2.0));
    o.adjacency(n, n) = 1;
  }
  for (int i = 0; i < N; ++i) {
    for (int j = i + 1; j < N; ++j) {
      if (o.adjacency(i, i) && o.adjacency(j, j) && rng.below(5) == 0) {
        o.adjacency(i, j) = o.adjacency(j, i) = 1;
      }
    }
  }
  return o;
}

Actions random_actions(grl::Rng& rng) {
  Actions a;
  for (int n = 0; n < N; ++n) a(n) = static_cast<std::int32_t>(rng.below(3));
  return a;
}

/// Actions as the buffer keeps them: zero where the slot is absent.
Actions stored_actions(const Actions& a, const Obs& s) {
  Actions out = a;
  for (int n = 0; n < N; ++n) if (s.mask(n) == 0) out(n) = 0;
  return out;
}

struct Loaded {
  Obs s, s_next;
  Actions a;
  float r = 0;
  std::uint8_t done = 0;
};
Loaded load(const Buffer& buf, std::int64_t p) {
  Loaded l;
  buf.load(p, l.s, l.s_next, l.a, l.r, l.done);
  return l;
}

}  // namespace

TEST_CASE("an entry of the 40x8 buffer is at most 2 KB and exactly the packed layout") {
  // features 1280 + adjacency 25 words + mask 1 word + reward 8 + per-slot rewards 160 +
  // actions 40 + flags, padded.
  CHECK(Buffer::bytes_per_transition == 1704);
  CHECK(Buffer::bytes_per_transition <= 2048);
  CHECK(Buffer::adjacency_words == 25);
  CHECK(Buffer::mask_words == 1);
}

TEST_CASE("round trip: every stored state and transition comes back exactly") {
  grl::Rng rng(7);
  Buffer buf(100);
  std::vector<Obs> states{random_obs(rng)};
  std::vector<Actions> actions;
  std::vector<double> rewards;
  for (int t = 0; t < 20; ++t) {
    states.push_back(random_obs(rng));
    actions.push_back(random_actions(rng));
    rewards.push_back(0.25 * t - 1.0);
    buf.push(states[t], actions[t], rewards[t], states[t + 1], t == 19, false);
  }
  REQUIRE(buf.size() == 20);
  CHECK(buf.stored_states() == 21);  // each state once
  for (int t = 0; t < 20; ++t) {
    const auto l = load(buf, t);
    CHECK(l.s == states[t]);
    CHECK(l.s_next == states[t + 1]);
    CHECK((l.a == stored_actions(actions[t], states[t])).all());
    CHECK(l.r == doctest::Approx(rewards[t]));
    CHECK(l.done == (t == 19 ? 1 : 0));
  }
}

TEST_CASE("per-slot rewards: stored as float and sampled, a shared reward fills every slot") {
  grl::Rng rng(11);
  Buffer buf(10);
  const Obs s0 = random_obs(rng), s1 = random_obs(rng), s2 = random_obs(rng);
  Eigen::Array<double, N, 1> per_slot;
  for (int n = 0; n < N; ++n) per_slot(n) = 0.5 * n - 3.0;
  buf.push(s0, random_actions(rng), 1.25, per_slot, s1, false, false);
  buf.push(s1, random_actions(rng), -2.5, s2, true, false);
  Buffer::agent_rewards_type r;
  buf.load_agent_rewards(0, r);
  for (int n = 0; n < N; ++n) CHECK(r(n) == static_cast<float>(0.5 * n - 3.0));
  CHECK(load(buf, 0).r == 1.25f);  // the shared reward is kept beside them
  buf.load_agent_rewards(1, r);
  CHECK((r == -2.5f).all());
  // sample() fills agent_rewards with the same values.
  grl::ReplaySample<N, F, float> sample(16);
  grl::Rng draw(3);
  buf.sample(draw, sample);
  for (int i = 0; i < sample.size(); ++i) {
    Buffer::agent_rewards_type expected;
    buf.load_agent_rewards(sample.indices[i], expected);
    CHECK((sample.agent_rewards[i] == expected).all());
  }
}

TEST_CASE("bit-packing: each single adjacency and mask bit lands where it belongs") {
  Buffer buf(2 * N * N + 2);
  const Obs empty;
  for (int k = 0; k < N * N; ++k) {
    Obs s;
    s.adjacency.data()[k] = 1;
    s.mask(k % N) = 1;
    Actions a = Actions::Zero();
    buf.push(s, a, 0.0, empty, true, false);
    const auto l = load(buf, 2 * k);
    INFO("bit " << k);
    CHECK(l.s == s);
    CHECK(l.s.adjacency.cast<int>().sum() == 1);
    CHECK(l.s.mask.cast<int>().sum() == 1);
  }
}

TEST_CASE("next-state linkage across episodes: terminal states carry no transition") {
  grl::Rng rng(3);
  Buffer buf(64);
  // Episode 1: 3 steps, ends done. Episode 2: 2 steps, ends truncated. Episode 3: 1 step.
  std::vector<Obs> e1{random_obs(rng), random_obs(rng), random_obs(rng), random_obs(rng)};
  std::vector<Obs> e2{random_obs(rng), random_obs(rng), random_obs(rng)};
  const Actions a = Actions::Ones();
  for (int t = 0; t < 3; ++t) buf.push(e1[t], a, 1.0 + t, e1[t + 1], t == 2, false);
  for (int t = 0; t < 2; ++t) buf.push(e2[t], a, 10.0 + t, e2[t + 1], false, t == 1);
  // A new episode whose first state equals the truncated one: truncation closed the episode,
  // so it is stored again rather than linked.
  buf.push(e2[2], a, 20.0, e1[0], false, false);
  CHECK(buf.size() == 6);
  CHECK(buf.stored_states() == 4 + 3 + 2);
  CHECK_FALSE(buf.has_transition(3));  // e1's terminal state
  CHECK_FALSE(buf.has_transition(6));  // e2's truncated last state
  CHECK(buf.has_transition(7));
  CHECK_FALSE(buf.has_transition(8));  // the newest state
  for (int t = 0; t < 3; ++t) CHECK(load(buf, t).s_next == e1[t + 1]);
  CHECK(load(buf, 2).done == 1);
  CHECK(load(buf, 5).done == 0);  // truncated is not terminal: it bootstraps
  CHECK(load(buf, 5).s_next == e2[2]);
  CHECK(load(buf, 7).s == e2[2]);
  CHECK(load(buf, 7).s_next == e1[0]);
  CHECK(load(buf, 7).r == 20.0f);
}

TEST_CASE("a push whose s is not the previous s' starts a new stored state") {
  grl::Rng rng(4);
  Buffer buf(16);
  const Obs s0 = random_obs(rng), s1 = random_obs(rng), x = random_obs(rng), y = random_obs(rng);
  const Actions a = Actions::Zero();
  buf.push(s0, a, 0.0, s1, false, false);
  buf.push(x, a, 1.0, y, false, false);
  CHECK(buf.stored_states() == 4);
  CHECK(buf.size() == 2);
  CHECK_FALSE(buf.has_transition(1));
  CHECK(load(buf, 2).s == x);
}

TEST_CASE("wrap-around at capacity keeps the newest transitions and their links") {
  grl::Rng rng(5);
  constexpr int capacity = 5;
  Buffer buf(capacity, 2);  // chunks of 2: the ring spans three chunks
  std::vector<Obs> states{random_obs(rng)};
  for (int t = 0; t < 12; ++t) {
    states.push_back(random_obs(rng));
    buf.push(states[t], Actions::Constant(t % 3), t, states[t + 1], false, false);
    CHECK(buf.size() == std::min(t + 1, capacity - 1));
  }
  // 13 states written into 5 slots: state k sits at k % 5; the newest (12) has no successor.
  CHECK(buf.stored_states() == capacity);
  std::map<float, int> rewards_seen;
  for (int p = 0; p < capacity; ++p) {
    if (!buf.has_transition(p)) {
      CHECK(p == 12 % capacity);
      continue;
    }
    const auto l = load(buf, p);
    const int t = static_cast<int>(l.r);
    CHECK(t % capacity == p);
    CHECK(l.s == states[t]);
    CHECK(l.s_next == states[t + 1]);  // across the ring boundary too (t = 9 at p = 4)
    ++rewards_seen[l.r];
  }
  CHECK(rewards_seen == std::map<float, int>{{8.f, 1}, {9.f, 1}, {10.f, 1}, {11.f, 1}});
}

TEST_CASE("storage grows by chunks, never allocating the capacity up front") {
  grl::Rng rng(6);
  Buffer buf(1'000'000, 256);
  CHECK(buf.allocated_bytes() == 0);
  const Obs s = random_obs(rng);
  buf.push(s, Actions::Zero(), 0.0, s, false, false);
  CHECK(buf.allocated_bytes() == 256 * Buffer::bytes_per_transition);
  for (int t = 0; t < 300; ++t) buf.push(s, Actions::Zero(), 0.0, s, false, false);
  CHECK(buf.allocated_bytes() == 2 * 256 * Buffer::bytes_per_transition);
}

TEST_CASE("sampling is uniform over transitions, never returns a terminal state, and is seeded") {
  grl::Rng rng(8);
  Buffer buf(32);
  // Four one-step episodes: 8 stored states, 4 transitions.
  for (int e = 0; e < 4; ++e) {
    buf.push(random_obs(rng), Actions::Zero(), e, random_obs(rng), true, false);
  }
  grl::ReplaySample<N, F, float> sample(50);
  std::map<float, int> counts;
  grl::Rng r1(11);
  for (int round = 0; round < 40; ++round) {
    buf.sample(r1, sample);
    for (int i = 0; i < sample.size(); ++i) {
      CHECK(buf.has_transition(sample.indices[i]));
      CHECK(sample.done[i] == 1);
      ++counts[sample.rewards[i]];
    }
  }
  REQUIRE(counts.size() == 4);
  for (const auto& [reward, c] : counts) {
    INFO("reward " << reward);
    CHECK(c > 400);  // 2000 draws over 4: expected 500, sd ≈ 19
    CHECK(c < 600);
  }
  // Same seed, same draws.
  grl::Rng a(99), b(99);
  grl::ReplaySample<N, F, float> sa(8), sb(8);
  buf.sample(a, sa);
  buf.sample(b, sb);
  CHECK(sa.indices == sb.indices);
  CHECK_THROWS_AS(Buffer(16).sample(a, sa), std::logic_error);
}

TEST_CASE("the checkpoint dump restores the buffer exactly and rejects damage") {
  grl::Rng rng(9);
  Buffer buf(10, 3);
  const Obs s0 = random_obs(rng);
  Obs s = s0;
  for (int t = 0; t < 14; ++t) {
    const Obs next = random_obs(rng);
    buf.push(s, random_actions(rng), t, next, t % 5 == 4, false);
    s = next;
  }
  grl::io::ByteWriter w;
  grl::write_replay(w, buf);
  Buffer copy(10, 4);
  grl::io::ByteReader r(w.bytes(), "test");
  grl::read_replay(r, copy);
  CHECK(r.remaining() == 0);
  CHECK(copy.size() == buf.size());
  CHECK(copy.stored_states() == buf.stored_states());
  for (int p = 0; p < 10; ++p) {
    REQUIRE(copy.has_transition(p) == buf.has_transition(p));
    if (!buf.has_transition(p)) continue;
    const auto x = load(buf, p), y = load(copy, p);
    CHECK(x.s == y.s);
    CHECK(x.s_next == y.s_next);
    CHECK((x.a == y.a).all());
    CHECK(x.r == y.r);
  }
  // The restored buffer continues the open episode like the original.
  const Obs next = random_obs(rng);
  buf.push(s, Actions::Zero(), 1.0, next, false, false);
  copy.push(s, Actions::Zero(), 1.0, next, false, false);
  CHECK(copy.stored_states() == buf.stored_states());
  CHECK(copy.size() == buf.size());

  SUBCASE("truncated dump") {
    grl::io::ByteReader cut(w.bytes().first(w.size() - 1), "cut");
    Buffer other(10);
    CHECK_THROWS_AS(grl::read_replay(cut, other), grl::io::CheckpointError);
  }
  SUBCASE("other capacity") {
    grl::io::ByteReader rr(w.bytes(), "cap");
    Buffer other(11);
    CHECK_THROWS_WITH_AS(grl::read_replay(rr, other), doctest::Contains("capacity 10"), grl::io::CheckpointError);
  }
}

TEST_CASE("invalid construction and actions are rejected with the value") {
  CHECK_THROWS_WITH_AS(Buffer(1), doctest::Contains("capacity 1"), std::invalid_argument);
  CHECK_THROWS_AS(Buffer(10, 0), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Buffer(std::int64_t{1} << 50), doctest::Contains("expected at most"),
                       std::invalid_argument);
  Buffer buf(4);
  Obs s;
  s.mask(3) = 1;
  Actions a = Actions::Zero();
  a(3) = 300;
  CHECK_THROWS_WITH_AS(buf.push(s, a, 0.0, s, false, false), doctest::Contains("action 300"),
                       std::invalid_argument);
}

TEST_CASE("bit-packing when N*N is not a multiple of 8 (the scalar tail)") {
  using Small = grl::GraphObservation<5, 2, float>;
  grl::ReplayBuffer<5, 2, float> buf(64);
  grl::Rng rng(12);
  std::vector<Small> states(9);
  for (auto& s : states) {
    for (int k = 0; k < 25; ++k) s.adjacency.data()[k] = static_cast<std::uint8_t>(rng.below(2));
    for (int n = 0; n < 5; ++n) s.mask(n) = static_cast<std::uint8_t>(rng.below(2));
    s.features.setRandom();
  }
  for (int t = 0; t < 8; ++t) {
    buf.push(states[t], grl::ActionVector<5>::Zero(), 0.0, states[t + 1], false, false);
  }
  for (int t = 0; t < 8; ++t) {
    Small s, next;
    grl::ActionVector<5> a;
    float r;
    std::uint8_t done;
    buf.load(t, s, next, a, r, done);
    CHECK(s == states[t]);
    CHECK(next == states[t + 1]);
  }
  CHECK(buf.stored_states() == 9);
}
