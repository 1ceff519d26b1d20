// Example 07: write your own target rule and plug it into the agent.
//
// Teaches: the agent's target rule is a policy type checked by the concept grl::TargetRule:
//   static constexpr bool uses_online_next;      // evaluate the online network on s'?
//   static constexpr const char* name;           // stored in checkpoints
//   static Scalar bootstrap(target_row, online_row);  // one slot's rows of Q'(s'), Q(s')
// The agent does the rest: y_i = r + γ (1 - done) m'_i bootstrap_i per AV slot i, with
// m'_i = 0 when that AV has left in s'. Here: an "expected ε-greedy" target (in the spirit
// of Expected SARSA, van Seijen et al. 2009): the value of s' under the ε-greedy policy
// that picks the online network's best action, priced by the target network,
//   bootstrap = (1 - ε) Q'(s', argmax_a Q(s', a)) + ε mean_a Q'(s', a).
// With ε = 0 it is exactly DoubleTarget. The program checks the rule on hand-computed rows,
// through grl::compute_targets, and by training an agent that uses it (exit 1 on failure).

#include "03_train_d3qn/leader_lane.hpp"  // FastParameters, run_episode, greedy_ratio

#include <grl/grl.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace {

template <int EpsilonPercent>
struct ExpectedGreedyTarget {
  static constexpr bool uses_online_next = true;  // the argmax comes from the online network
  static constexpr const char* name = "expected-greedy";
  static constexpr double epsilon = EpsilonPercent / 100.0;

  template <class Row>
  static typename Row::Scalar bootstrap(const Row& target_row, const Row& online_row) {
    using S = typename Row::Scalar;
    Eigen::Index best = 0;
    online_row.maxCoeff(&best);
    return S(1 - epsilon) * target_row(best) + S(epsilon) * target_row.mean();
  }
};
using MyTarget = ExpectedGreedyTarget<10>;
static_assert(grl::TargetRule<MyTarget>, "a target rule must satisfy grl::TargetRule");

using example::N, example::F, example::A;
// Plug it in: Agent<network, target rule[, loss]>. Dueling head + this rule.
using MyAgent = grl::Agent<grl::GraphQNetwork<N, F, A, float, grl::DuelingHead<A>>, MyTarget>;

bool near(double a, double b) { return std::abs(a - b) < 1e-6; }

}  // namespace

int main() {
  int failures = 0;
  // 1. By hand: Q'(s') = [1, 2, 3]; the online network prefers action 0, so
  //    (1 - 0.1) * 1 + 0.1 * mean(1, 2, 3) = 0.9 + 0.2 = 1.1.
  Eigen::Matrix<float, 1, 3> target_row(1, 2, 3), online_row(5, 0, 1);
  const float b = MyTarget::bootstrap(target_row, online_row);
  std::printf("bootstrap([1 2 3], argmax online = 0) = %.4f (by hand 1.1)\n", b);
  failures += !near(b, 1.1);
  failures += !near(ExpectedGreedyTarget<0>::bootstrap(target_row, online_row),
                    grl::DoubleTarget::bootstrap(target_row, online_row));

  // 2. Through compute_targets: one graph, two slots; slot 1 left in s' (no bootstrap).
  Eigen::Matrix<float, 2, 3, Eigen::RowMajor> q_next_target, q_next_online;
  q_next_target << 1, 2, 3, 7, 8, 9;
  q_next_online << 5, 0, 1, 0, 0, 1;
  const std::vector<std::int32_t> actions{0, 2};
  const std::vector<float> rewards{0.5f};
  const std::vector<std::uint8_t> done{0}, mask{1, 1}, next_mask{1, 0};
  // agent_rewards empty: every slot's target uses its graph's shared reward.
  const grl::TdBatch<float> td{.graphs = 1, .nodes = 2, .actions = actions, .rewards = rewards,
                               .agent_rewards = {}, .done = done, .mask = mask,
                               .next_mask = next_mask, .gamma = 0.9f, .discounts = {}};
  std::vector<float> y(2);
  grl::compute_targets<MyTarget>(q_next_target, q_next_online, td, std::span<float>(y));
  std::printf("targets: slot 0 %.4f (by hand 0.5 + 0.9 * 1.1 = 1.49), slot 1 %.4f (left: 0.5)\n",
              y[0], y[1]);
  failures += !near(y[0], 1.49) + !near(y[1], 0.5);

  // 3. Training with it, as in example 03.
  MyAgent agent{example::FastParameters{}};
  example::Env env;
  for (std::uint64_t e = 1; agent.steps() < 1500; ++e) example::run_episode(agent, env, e, true);
  const double ratio = example::greedy_ratio(agent);
  std::printf("agent with target rule '%s': %lld updates, greedy return %.1f%% of the optimum\n",
              MyTarget::name, static_cast<long long>(agent.updates()), 100 * ratio);
  failures += ratio < 0.9;

  if (failures != 0) {
    std::printf("FAILED: %d check(s)\n", failures);
    return 1;
  }
  std::printf("OK\n");
  return 0;
}
