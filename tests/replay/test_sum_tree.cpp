// The sum tree: prefix-sum search by hand, growth, a rebuilt tree, rejected input, and
// sampling frequencies against the weights (χ², fixed seed).

#include <grl/core/rng.hpp>
#include <grl/replay/sum_tree.hpp>

#include "chi_squared.hpp"

#include <doctest/doctest.h>

#include <limits>
#include <map>
#include <vector>

TEST_CASE("sum tree: the total, and find() by prefix sums, skipping zero weights") {
  grl::SumTree tree(6);
  CHECK(tree.total() == 0.0);
  CHECK(tree.leaves() == 0);
  const std::vector<double> w{1, 0, 3, 2, 0, 4};
  for (std::int64_t i = 0; i < 6; ++i) tree.set(i, w[static_cast<std::size_t>(i)]);
  CHECK(tree.total() == 10.0);
  CHECK(tree.leaves() == 8);  // grown to the next power of two
  // Intervals: 0 → [0, 1), 2 → [1, 4), 3 → [4, 6), 5 → [6, 10).
  CHECK(tree.find(0.0) == 0);
  CHECK(tree.find(0.999) == 0);
  CHECK(tree.find(1.0) == 2);
  CHECK(tree.find(3.999) == 2);
  CHECK(tree.find(4.0) == 3);
  CHECK(tree.find(5.999) == 3);
  CHECK(tree.find(6.0) == 5);
  CHECK(tree.find(9.999) == 5);
  // Out of [0, total): clamped to the first / last position of nonzero weight.
  CHECK(tree.find(10.0) == 5);
  CHECK(tree.find(1e300) == 5);
  CHECK(tree.find(-3.0) == 0);
  CHECK(tree.find(std::numeric_limits<double>::quiet_NaN()) == 0);
  tree.set(5, 0.0);
  CHECK(tree.total() == 6.0);
  CHECK(tree.find(9.0) == 3);  // the last nonzero is now 3
  tree.set(0, 0.0);
  CHECK(tree.find(0.0) == 2);  // the first nonzero is now 2
  CHECK(tree.get(2) == 3.0);
  CHECK(tree.get(4) == 0.0);
}

TEST_CASE("sum tree: growth by doubling, only for nonzero weights, a rebuilt tree samples the same") {
  grl::SumTree tree(1000);
  tree.set(999, 0.0);
  CHECK(tree.leaves() == 0);  // a zero needs no storage
  tree.set(0, 0.5);
  CHECK(tree.leaves() == 1);
  tree.set(1, 0.25);
  CHECK(tree.leaves() == 2);
  tree.set(2, 0.125);
  CHECK(tree.leaves() == 4);
  tree.set(999, 2.0);
  CHECK(tree.leaves() == 1024);
  CHECK(tree.total() == 2.875);  // exact in binary
  grl::Rng rng(3);
  std::vector<double> leaves(1000);
  for (auto& x : leaves) x = rng.below(3) == 0 ? 0.0 : rng.uniform01();
  for (std::int64_t i = 0; i < 1000; ++i) tree.set(i, leaves[static_cast<std::size_t>(i)]);
  grl::SumTree rebuilt(1000);
  rebuilt.assign(std::span<const double>(leaves).first(700));
  for (std::int64_t i = 700; i < 1000; ++i) rebuilt.set(i, leaves[static_cast<std::size_t>(i)]);
  CHECK(rebuilt.total() == tree.total());
  for (int k = 0; k < 2000; ++k) {
    const double u = rng.uniform01() * tree.total();
    CHECK(rebuilt.find(u) == tree.find(u));
    CHECK(leaves[static_cast<std::size_t>(tree.find(u))] > 0.0);
  }
}

TEST_CASE("sum tree: invalid positions and weights are rejected with the value") {
  grl::SumTree tree(4);
  CHECK_THROWS_WITH_AS(tree.set(4, 1.0), doctest::Contains("position 4, expected 0..3"), std::out_of_range);
  CHECK_THROWS_WITH_AS(tree.set(1, -1.0), doctest::Contains("weight -1"), std::invalid_argument);
  CHECK_THROWS_AS(tree.set(1, std::numeric_limits<double>::infinity()), std::invalid_argument);
  CHECK_THROWS_AS(tree.set(1, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  CHECK_THROWS_AS(tree.find(0.5), std::logic_error);  // every weight 0
  const std::vector<double> bad{1.0, -2.0};
  CHECK_THROWS_WITH_AS(tree.assign(bad), doctest::Contains("weight -2"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(grl::SumTree(0), doctest::Contains("capacity 0"), std::invalid_argument);
}

TEST_CASE("sum tree: sampling frequencies follow the weights (chi-squared, fixed seed)") {
  // Ten positions, two of weight 0 (never drawn): 8 classes, 7 degrees of freedom.
  const std::vector<double> w{5, 1, 0, 3, 8, 2, 0.5, 4, 0, 6.5};
  grl::SumTree tree(10);
  double total = 0;
  std::map<std::int64_t, double> probability;
  for (std::int64_t i = 0; i < 10; ++i) {
    tree.set(i, w[static_cast<std::size_t>(i)]);
    total += w[static_cast<std::size_t>(i)];
  }
  for (std::int64_t i = 0; i < 10; ++i) {
    if (w[static_cast<std::size_t>(i)] > 0) probability[i] = w[static_cast<std::size_t>(i)] / total;
  }
  grl::Rng rng(2016);
  std::map<std::int64_t, long> counts;
  constexpr long draws = 200'000;
  for (long k = 0; k < draws; ++k) ++counts[tree.find(rng.uniform01() * tree.total())];
  CHECK(counts.count(2) == 0);
  CHECK(counts.count(8) == 0);
  // scipy.stats.chi2.ppf(0.999, 7) = 24.3219: exceeded by chance once in a thousand seeds.
  CHECK(grl_test::chi_squared(counts, probability, draws) < 24.3219);
}
