// DQN and Double-DQN targets and the two losses against hand-computed values on a tiny
// batch: two graphs of three slots (slot 0 an HV), an AV that leaves between s and s', a
// terminal transition and masked rows that must get no gradient.

#include <grl/rl/targets.hpp>

#include <doctest/doctest.h>

#include <array>

namespace {

using Q = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct Tiny {
  // Graph 0: slot 1 stays, slot 2 leaves (present in s, not in s'); r = 1, not done.
  // Graph 1: slot 1 present, slot 2 empty; r = −2, done.
  std::array<std::int32_t, 6> actions{0, 0, 1, 0, 2, 0};
  std::array<double, 2> rewards{1.0, -2.0};
  std::array<std::uint8_t, 2> done{0, 1};
  std::array<std::uint8_t, 6> mask{0, 1, 1, 0, 1, 0};
  std::array<std::uint8_t, 6> next_mask{0, 1, 0, 0, 1, 0};
  Q q_next_target{6, 3}, q_next_online{6, 3}, q{6, 3};

  Tiny() {
    q_next_target << 9, 9, 9,   // HV: never read
        1, 3, 2,                // slot 1: max 3 at action 1
        5, 6, 7,                // left in s': must not bootstrap
        9, 9, 9,                //
        4, 0, 1,                // done: must not bootstrap
        9, 9, 9;
    q_next_online << 0, 0, 0,
        0.5, 0.1, 0.9,          // online argmax = 2 → Double reads q_next_target(1, 2) = 2
        0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0;
    q << 5, 5, 5,               // HV row with nonzero Q: must get zero gradient
        2, 1, 0,                // action 0
        0, 3, 0,                // action 1
        5, 5, 5,
        0, 0, -1,               // action 2
        0, 0, 0;
  }
  grl::TdBatch<double> batch() const {
    grl::TdBatch<double> b;
    b.graphs = 2;
    b.nodes = 3;
    b.actions = actions;
    b.rewards = rewards;
    b.done = done;
    b.mask = mask;
    b.next_mask = next_mask;
    b.gamma = 0.5;
    return b;
  }
};

}  // namespace

TEST_CASE("plain DQN target: y = r + γ max Q'(s'), no bootstrap after done or an exit") {
  Tiny t;
  std::array<double, 6> y{};
  grl::compute_targets<grl::PlainTarget>(t.q_next_target, t.q_next_online, t.batch(),
                                         std::span<double>(y));
  CHECK(y == std::array<double, 6>{0, 1 + 0.5 * 3, 1, 0, -2, 0});
}

TEST_CASE("Double DQN target: argmax from the online network, value from the target") {
  Tiny t;
  std::array<double, 6> y{};
  grl::compute_targets<grl::DoubleTarget>(t.q_next_target, t.q_next_online, t.batch(),
                                          std::span<double>(y));
  CHECK(y == std::array<double, 6>{0, 1 + 0.5 * 2, 1, 0, -2, 0});
}

TEST_CASE("per-slot rewards replace the graph's shared reward in each slot's target") {
  Tiny t;
  const std::array<double, 6> per_slot{100, 10, 20, 100, 30, 100};  // HV/empty rows: never read
  auto b = t.batch();
  b.agent_rewards = per_slot;
  std::array<double, 6> y{};
  grl::compute_targets<grl::PlainTarget>(t.q_next_target, t.q_next_online, b, std::span<double>(y));
  CHECK(y == std::array<double, 6>{0, 10 + 0.5 * 3, 20, 0, 30, 0});
  const std::array<double, 4> wrong_size{};
  b.agent_rewards = wrong_size;
  CHECK_THROWS_WITH_AS(grl::compute_targets<grl::PlainTarget>(t.q_next_target, t.q_next_online, b, std::span<double>(y)),
                       doctest::Contains("per slot 4"), std::invalid_argument);
}

TEST_CASE("Double DQN breaks argmax ties at the lowest action") {
  Eigen::Matrix<double, 1, 3> target(10, 20, 30), online(1, 1, 1);
  CHECK(grl::DoubleTarget::bootstrap(target, online) == 10);
  online << 0, 2, 2;
  CHECK(grl::DoubleTarget::bootstrap(target, online) == 20);
}

TEST_CASE("truncation is not termination: a not-done transition bootstraps") {
  Tiny t;
  t.done = {0, 0};  // graph 1 now only truncated
  std::array<double, 6> y{};
  grl::compute_targets<grl::PlainTarget>(t.q_next_target, t.q_next_online, t.batch(),
                                         std::span<double>(y));
  CHECK(y[4] == -2 + 0.5 * 4);
}

TEST_CASE("squared TD loss: mean over present AV slots, gradient only at the taken actions") {
  Tiny t;
  std::array<double, 6> y{0, 2.5, 1, 0, -2, 0};
  Q dq = Q::Constant(6, 3, 42.0);  // stale values must be overwritten
  const double loss = grl::td_loss(grl::SquaredLoss{}, t.q, std::span<const double>(y), t.batch(), dq);
  // δ = Q − y: slot (0,1) a0: 2 − 2.5 = −0.5; (0,2) a1: 3 − 1 = 2; (1,1) a2: −1 + 2 = 1.
  CHECK(loss == doctest::Approx((0.25 + 4.0 + 1.0) / 3));
  Q expected = Q::Zero(6, 3);
  expected(1, 0) = 2 * -0.5 / 3;
  expected(2, 1) = 2 * 2.0 / 3;
  expected(4, 2) = 2 * 1.0 / 3;
  CHECK((dq - expected).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(dq.row(0).isZero());  // masked HV rows: zero gradient
  CHECK(dq.row(3).isZero());
  CHECK(dq.row(5).isZero());
}

TEST_CASE("importance weights scale each graph's loss terms and gradients, all 1 is the unweighted loss") {
  Tiny t;
  std::array<double, 6> y{0, 2.5, 1, 0, -2, 0};
  // δ as above: graph 0 holds (0,1) −0.5 and (0,2) 2; graph 1 holds (1,1) 1. Weights 0.5, 1.
  const std::array<double, 2> w{0.5, 1.0};
  Q dq = Q::Constant(6, 3, 42.0);
  const double loss = grl::td_loss(grl::SquaredLoss{}, t.q, std::span<const double>(y), t.batch(), dq,
                                   std::span<const double>(w));
  CHECK(loss == doctest::Approx((0.5 * 0.25 + 0.5 * 4.0 + 1.0 * 1.0) / 3));
  CHECK(dq(1, 0) == doctest::Approx(0.5 * 2 * -0.5 / 3));
  CHECK(dq(2, 1) == doctest::Approx(0.5 * 2 * 2.0 / 3));
  CHECK(dq(4, 2) == doctest::Approx(2 * 1.0 / 3));
  CHECK(dq.row(0).isZero());
  const std::array<double, 2> ones{1.0, 1.0};
  Q dq1(6, 3), dq0(6, 3);
  CHECK(grl::td_loss(grl::SquaredLoss{}, t.q, std::span<const double>(y), t.batch(), dq1, std::span<const double>(ones)) ==
        grl::td_loss(grl::SquaredLoss{}, t.q, std::span<const double>(y), t.batch(), dq0));
  CHECK(dq1 == dq0);
  const std::array<double, 3> wrong{1, 1, 1};
  CHECK_THROWS_WITH_AS(grl::td_loss(grl::SquaredLoss{}, t.q, std::span<const double>(y), t.batch(), dq,
                                    std::span<const double>(wrong)),
                       doctest::Contains("3 weights, expected one per graph (2)"), std::invalid_argument);
}

TEST_CASE("Huber loss: quadratic inside κ, linear outside, clipped gradient") {
  Tiny t;
  std::array<double, 6> y{0, 2.5, 1, 0, -2, 0};
  grl::AgentParameters p;
  p.huber_delta = 1.0;
  Q dq(6, 3);
  const double loss = grl::td_loss(grl::HuberLoss(p), t.q, std::span<const double>(y), t.batch(), dq);
  // 0.5·0.25, 1·(2 − 0.5), 0.5·1
  CHECK(loss == doctest::Approx((0.125 + 1.5 + 0.5) / 3));
  CHECK(dq(1, 0) == doctest::Approx(-0.5 / 3));
  CHECK(dq(2, 1) == doctest::Approx(1.0 / 3));
  CHECK(dq(4, 2) == doctest::Approx(1.0 / 3));
  CHECK(dq.row(0).isZero());
  // ConfiguredLoss follows AgentParameters::loss.
  p.loss = grl::LossKind::huber;
  Q dq2(6, 3);
  CHECK(grl::td_loss(grl::ConfiguredLoss(p), t.q, std::span<const double>(y), t.batch(), dq2) ==
        doctest::Approx(loss));
  p.loss = grl::LossKind::squared;
  CHECK(grl::td_loss(grl::ConfiguredLoss(p), t.q, std::span<const double>(y), t.batch(), dq2) ==
        doctest::Approx(5.25 / 3));
  p.huber_delta = 0.0;
  p.loss = grl::LossKind::huber;
  CHECK_THROWS_WITH_AS(grl::HuberLoss{p}, doctest::Contains("huber_delta = 0"), std::invalid_argument);
}

TEST_CASE("no present AV: zero loss and zero gradient") {
  Tiny t;
  t.mask = {0, 0, 0, 0, 0, 0};
  std::array<double, 6> y{};
  Q dq = Q::Ones(6, 3);
  CHECK(grl::td_loss(grl::SquaredLoss{}, t.q, std::span<const double>(y), t.batch(), dq) == 0.0);
  CHECK(dq.isZero());
}

TEST_CASE("inconsistent sizes and out-of-range actions are rejected") {
  Tiny t;
  std::array<double, 6> y{};
  Q small(4, 3);
  CHECK_THROWS_WITH_AS(grl::compute_targets<grl::PlainTarget>(small, small, t.batch(), std::span<double>(y)),
                       doctest::Contains("Q rows 4"), std::invalid_argument);
  t.actions[1] = 3;
  Q dq(6, 3);
  CHECK_THROWS_WITH_AS(grl::td_loss(grl::SquaredLoss{}, t.q, std::span<const double>(y), t.batch(), dq),
                       doctest::Contains("action 3"), std::invalid_argument);
}
