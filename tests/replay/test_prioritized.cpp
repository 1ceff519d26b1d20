// The prioritized sampler: batch frequencies against the priorities (χ²), importance weights
// and β's annealing by hand, priorities kept in step with the ring, and the priorities'
// checkpoint bytes.

#include <grl/replay/persist.hpp>
#include <grl/replay/prioritized.hpp>

#include "chi_squared.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <vector>

namespace {

constexpr int N = 4;
constexpr int F = 2;
using Obs = grl::GraphObservation<N, F, float>;
using Buffer = grl::ReplayBuffer<N, F, float>;
using Sampler = grl::PrioritizedSampler<N, F, float>;
using Sample = grl::ReplaySample<N, F, float>;

/// A distinct state: its features carry `tag`; every slot present.
Obs state(float tag) {
  Obs s;
  s.features.setConstant(tag);
  s.mask.setOnes();
  for (int n = 0; n < N; ++n) s.adjacency(n, n) = 1;
  return s;
}

/// One episode of `steps` transitions pushed into buffer and sampler alike.
void push_episode(Buffer& buffer, Sampler& sampler, float first_tag, int steps, bool done) {
  for (int t = 0; t < steps; ++t) {
    buffer.push(state(first_tag + t), grl::ActionVector<N>::Ones(), 0.0, state(first_tag + t + 1),
                done && t == steps - 1, !done && t == steps - 1);
    sampler.after_push(buffer);
  }
}

}  // namespace

TEST_CASE("prioritized sampler: stratified batches follow p^alpha (chi-squared, fixed seed)") {
  // Ten transitions (one episode of 10 steps), priorities |δ| + ε set by hand, α = 0.5.
  Buffer buffer(32);
  grl::PriorityOptions o;
  o.alpha = 0.5;
  o.epsilon = 0.25;
  Sampler sampler(32, o);
  push_episode(buffer, sampler, 0.0f, 10, false);
  std::vector<std::int64_t> positions;
  std::vector<double> errors;
  for (std::int64_t p = 0; p < 10; ++p) {
    positions.push_back(p);
    errors.push_back(static_cast<double>((p * 7) % 10));  // 0, 7, 4, 1, 8, 5, 2, 9, 6, 3
  }
  sampler.update_priorities(positions, errors);
  std::map<std::int64_t, double> probability;
  double total = 0;
  for (std::int64_t p = 0; p < 10; ++p) total += std::sqrt(errors[static_cast<std::size_t>(p)] + 0.25);
  for (std::int64_t p = 0; p < 10; ++p) probability[p] = std::sqrt(errors[static_cast<std::size_t>(p)] + 0.25) / total;
  CHECK(sampler.tree().total() == doctest::Approx(total).epsilon(1e-12));
  Sample sample(32);
  grl::Rng rng(7);
  std::map<std::int64_t, long> counts;
  constexpr int batches = 5000;
  bool only_transitions = true;
  for (int k = 0; k < batches; ++k) {
    sampler.draw(buffer, rng, sample, 0);
    for (int i = 0; i < sample.size(); ++i) {
      only_transitions = only_transitions && buffer.has_transition(sample.indices[static_cast<std::size_t>(i)]);
      ++counts[sample.indices[static_cast<std::size_t>(i)]];
    }
  }
  CHECK(only_transitions);
  CHECK(counts.size() == 10);  // the newest state (position 10) is never drawn
  // scipy.stats.chi2.ppf(0.999, 9) = 27.8772. Stratification only lowers the variance.
  CHECK(grl_test::chi_squared(counts, probability, 32L * batches) < 27.8772);
}

TEST_CASE("prioritized sampler: importance weights and beta's annealing by hand") {
  Buffer buffer(16);
  grl::PriorityOptions o;
  o.alpha = 0.7;
  o.beta = 0.4;
  o.beta_steps = 100;
  o.epsilon = 0.5;
  Sampler sampler(16, o);
  push_episode(buffer, sampler, 0.0f, 4, true);  // 4 transitions at 0..3, state 4 terminal
  CHECK(sampler.beta(0) == 0.4);
  CHECK(sampler.beta(50) == doctest::Approx(0.7));
  CHECK(sampler.beta(100) == 1.0);
  CHECK(sampler.beta(5000) == 1.0);
  CHECK(Sampler(16, grl::PriorityOptions{0.6, 0.4, 0, 1e-6}).beta(0) == 1.0);  // no annealing: β = 1
  const std::vector<std::int64_t> positions{0, 1, 2, 3};
  const std::vector<double> errors{1.5, 3.5, 0.0, 7.5};  // p = |δ| + 0.5: 2, 4, 0.5, 8
  sampler.update_priorities(positions, errors);
  const std::vector<double> p{2, 4, 0.5, 8};
  double sum = 0;
  for (double x : p) sum += std::pow(x, 0.7);
  Sample sample(6);
  grl::Rng rng(5);
  for (std::int64_t step : {0, 50, 100}) {
    sampler.draw(buffer, rng, sample, step);
    const double beta = step == 0 ? 0.4 : (step == 50 ? 0.7 : 1.0);
    // w_j = (N·P(j))^−β / max over the batch, N = 4 transitions.
    std::vector<double> w;
    for (int i = 0; i < sample.size(); ++i) {
      const double probability = std::pow(p[static_cast<std::size_t>(sample.indices[static_cast<std::size_t>(i)])], 0.7) / sum;
      w.push_back(std::pow(4.0 * probability, -beta));
    }
    const double largest = *std::max_element(w.begin(), w.end());
    for (int i = 0; i < sample.size(); ++i) {
      CAPTURE(step);
      CAPTURE(i);
      CHECK(sample.weights[static_cast<std::size_t>(i)] == doctest::Approx(w[static_cast<std::size_t>(i)] / largest).epsilon(1e-6));
      CHECK(sample.weights[static_cast<std::size_t>(i)] <= 1.0f);
    }
  }
  // A new transition gets the largest priority so far: p = 8.
  push_episode(buffer, sampler, 10.0f, 1, false);
  CHECK(sampler.max_priority() == 8.0);
  CHECK(sampler.tree().get(buffer.last_pushed_position()) == std::pow(8.0, 0.7));
  CHECK(sampler.tree().get(buffer.newest_position()) == 0.0);
  CHECK_THROWS_WITH_AS(Sampler(16, grl::PriorityOptions{1.5, 0.4, 10, 1e-6}), doctest::Contains("alpha = 1.5"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(Sampler(16, grl::PriorityOptions{0.5, 0.4, 10, 0.0}), doctest::Contains("epsilon = 0"),
                       std::invalid_argument);
}

TEST_CASE("prioritized sampler: priorities follow the ring through episode ends and overwrites") {
  // A small ring of 7 entries, episodes of 1 to 4 steps ending done or truncated: after every
  // push, exactly the positions carrying a transition have a nonzero priority.
  Buffer buffer(7, 3);
  Sampler sampler(7, grl::PriorityOptions{});
  grl::Rng rng(4);
  Sample sample(5);
  float tag = 0;
  for (int e = 0; e < 30; ++e) {
    const int steps = 1 + static_cast<int>(rng.below(4));
    push_episode(buffer, sampler, tag, steps, rng.below(2) == 0);
    tag += 100;
    for (std::int64_t p = 0; p < 7; ++p) {
      CAPTURE(e);
      CAPTURE(p);
      CHECK((sampler.tree().get(p) > 0.0) == buffer.has_transition(p));
    }
    sampler.draw(buffer, rng, sample, 0);
    for (int i = 0; i < sample.size(); ++i) CHECK(buffer.has_transition(sample.indices[static_cast<std::size_t>(i)]));
    std::vector<double> errors(5);
    for (auto& x : errors) x = rng.uniform(0.0, 3.0);
    sampler.update_priorities(std::span<const std::int64_t>(sample.indices).first(5), errors);
  }
  // A non-finite error keeps the tree valid: the largest priority so far.
  const std::vector<std::int64_t> one{sample.indices[0]};
  const std::vector<double> inf{std::numeric_limits<double>::infinity()};
  sampler.update_priorities(one, inf);
  CHECK(std::isfinite(sampler.tree().total()));
  CHECK(sampler.tree().get(one[0]) == std::pow(sampler.max_priority(), 0.6));
}

TEST_CASE("priorities' checkpoint bytes: an exact round trip, and damage is named") {
  Buffer buffer(12, 5);
  grl::PriorityOptions o;
  o.alpha = 0.8;
  Sampler sampler(12, o);
  push_episode(buffer, sampler, 0.0f, 4, true);
  push_episode(buffer, sampler, 10.0f, 3, false);
  const std::vector<std::int64_t> positions{0, 2, 5};
  const std::vector<double> errors{0.3, 2.5, 1.25};
  sampler.update_priorities(positions, errors);
  grl::io::ByteWriter w;
  grl::write_priorities(w, sampler, buffer);
  CHECK(w.size() == 16 + 8 * static_cast<std::size_t>(buffer.stored_states()));
  Sampler copy(12, o);
  {
    grl::io::ByteReader r(w.bytes(), "test");
    grl::read_priorities(r, copy, buffer);
  }
  CHECK(copy.max_priority() == sampler.max_priority());
  CHECK(copy.tree().total() == sampler.tree().total());
  for (std::int64_t p = 0; p < 12; ++p) CHECK(copy.tree().get(p) == sampler.tree().get(p));
  grl::Rng a(9), b(9);
  Sample sa(16), sb(16);
  sampler.draw(buffer, a, sa, 7);
  copy.draw(buffer, b, sb, 7);
  CHECK(sa.indices == sb.indices);
  CHECK(sa.weights == sb.weights);

  auto damaged = [&](std::size_t offset, double value) {
    std::vector<std::byte> bytes(w.bytes().begin(), w.bytes().end());
    std::memcpy(bytes.data() + offset, &value, sizeof value);
    return bytes;
  };
  auto read = [&](std::span<const std::byte> bytes) {
    Sampler target(12, o);
    grl::io::ByteReader r(bytes, "damaged");
    grl::read_priorities(r, target, buffer);
  };
  SUBCASE("a zero where a transition is") {
    CHECK_THROWS_WITH_AS(read(damaged(16 + 8 * 2, 0.0)),
                         doctest::Contains("priority 0 at replay position 2, expected a finite number > 0"),
                         grl::io::CheckpointError);
  }
  SUBCASE("a priority where no transition is") {
    CHECK_THROWS_WITH_AS(read(damaged(16 + 8 * 4, 1.0)), doctest::Contains("at replay position 4, expected 0"),
                         grl::io::CheckpointError);
  }
  SUBCASE("a negative or non-finite priority") {
    CHECK_THROWS_AS(read(damaged(16, -1.0)), grl::io::CheckpointError);
    CHECK_THROWS_AS(read(damaged(16, std::numeric_limits<double>::quiet_NaN())), grl::io::CheckpointError);
  }
  SUBCASE("a bad largest priority") {
    CHECK_THROWS_WITH_AS(read(damaged(8, 0.0)), doctest::Contains("largest priority 0"), grl::io::CheckpointError);
  }
  SUBCASE("another count, truncated, trailing bytes") {
    Buffer other(12);
    Sampler target(12, o);
    grl::io::ByteReader r(w.bytes(), "count");
    CHECK_THROWS_WITH_AS(grl::read_priorities(r, target, other),
                         doctest::Contains("priorities for 9 stored states, the replay holds 0"), grl::io::CheckpointError);
    CHECK_THROWS_WITH_AS(read(w.bytes().first(w.size() - 1)), doctest::Contains("truncated"), grl::io::CheckpointError);
    std::vector<std::byte> longer(w.bytes().begin(), w.bytes().end());
    longer.push_back(std::byte{0});
    CHECK_THROWS_WITH_AS(read(longer), doctest::Contains("1 bytes after the priorities"), grl::io::CheckpointError);
  }
}

TEST_CASE("the samplers' importance weights for the agent: none for uniform, the batch's drawn ones") {
  Buffer buffer(16);
  Sampler sampler(16, grl::PriorityOptions{});
  push_episode(buffer, sampler, 0.0f, 6, true);
  sampler.update_priorities(std::vector<std::int64_t>{0, 1, 2}, std::vector<double>{4.0, 0.5, 2.0});
  Sample sample(4);
  grl::Rng rng(3);
  sampler.draw(buffer, rng, sample, 0);
  const auto w = sampler.weights(sample, 3);
  REQUIRE(w.size() == 3);
  CHECK(w.data() == sample.weights.data());
  CHECK(*std::min_element(sample.weights.begin(), sample.weights.end()) < 1.0f);  // not all 1: weights matter
  const grl::UniformSampler<N, F, float> uniform;
  CHECK(uniform.weights(sample, 3).empty());  // every weight 1
}
