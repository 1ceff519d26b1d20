#pragma once
// Per-agent TD targets and losses of the DQN family (docs/semantics.md). Rows of every Q
// matrix are b*N + n (graph b, slot n), columns the A actions. For slot i of graph b with
// mask_i(s) = 1:
//   y_i = r_b,i + γ (1 − done_b) m'_i · bootstrap_i,
//   PlainTarget  (Mnih et al. 2015):      bootstrap_i = max_a Q'(s')_i,a
//   DoubleTarget (van Hasselt et al. 2016): bootstrap_i = Q'(s')_i,argmax_a Q(s')_i,a
// where Q' is the target network and m'_i = mask_i(s') (an AV that left ends its own
// bootstrap). Truncation (the horizon) is not `done`: it still bootstraps. r_b,i is the
// graph's shared reward r_b unless a reward per slot is given (TdBatch::agent_rewards). The loss averages
// over the slots present in s; dL/dQ is nonzero only at (present slot, taken action).
//
// n-step returns (TdBatch::discounts given): r_b,i is slot i's return G_i over its steps and
// γ is replaced by the row's own discount d_i = γ^m_i, 0 where the return ended without a
// bootstrap (the replay forms both, replay/replay_buffer.hpp):
//   y_i = G_i + (1 − done_b) m'_i d_i · bootstrap_i.
// Prioritized replay weighs each graph's terms in the loss by its importance weight w_b
// (td_loss's `weights`): L = Σ_i w_b(i) ℓ(δ_i) / present.

#include <grl/rl/parameters.hpp>

#include <Eigen/Core>

#include <concepts>
#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace grl {

namespace detail {
using ProbeRow = Eigen::Matrix<float, 1, 3>;
}

/// A target rule: the bootstrap value of one slot from its rows of Q'(s') and Q(s').
/// `uses_online_next` says whether the online network must be evaluated on s'.
template <class T>
concept TargetRule = requires(const detail::ProbeRow& target_row, const detail::ProbeRow& online_row) {
  { T::uses_online_next } -> std::convertible_to<bool>;
  { T::bootstrap(target_row, online_row) } -> std::convertible_to<float>;
  { T::name } -> std::convertible_to<const char*>;
};

struct PlainTarget {
  static constexpr bool uses_online_next = false;
  static constexpr const char* name = "plain";
  template <class Row>
  static typename Row::Scalar bootstrap(const Row& target_row, const Row& /*online_row*/) {
    return target_row.maxCoeff();
  }
};

struct DoubleTarget {
  static constexpr bool uses_online_next = true;
  static constexpr const char* name = "double";
  /// The first maximum of the online row picks the action (ties: the lowest index).
  template <class Row>
  static typename Row::Scalar bootstrap(const Row& target_row, const Row& online_row) {
    Eigen::Index best = 0;
    for (Eigen::Index a = 1; a < online_row.size(); ++a) {
      if (online_row(a) > online_row(best)) best = a;
    }
    return target_row(best);
  }
};

/// A loss of the TD error δ = Q − y: value and dvalue/dδ, built from the agent's parameters.
template <class L>
concept LossPolicy = std::constructible_from<L, const AgentParameters&> && requires(const L& l, float d) {
  { l.value(d) } -> std::convertible_to<float>;
  { l.derivative(d) } -> std::convertible_to<float>;
};

/// δ², the paper's squared TD error.
struct SquaredLoss {
  SquaredLoss() = default;
  explicit SquaredLoss(const AgentParameters&) {}
  template <class S> S value(S d) const { return d * d; }
  template <class S> S derivative(S d) const { return S(2) * d; }
};

/// Huber with threshold κ: δ²/2 for |δ| ≤ κ, else κ(|δ| − κ/2) (pfrl's smooth L1 for κ = 1).
struct HuberLoss {
  double delta = 1.0;
  HuberLoss() = default;
  explicit HuberLoss(const AgentParameters& p) : HuberLoss(validated(p)) {}
  explicit HuberLoss(const ValidParameters& p) : delta(p->huber_delta) {}
  template <class S> S value(S d) const {
    const S k = static_cast<S>(delta);
    const S a = std::abs(d);
    return a <= k ? S(0.5) * d * d : k * (a - S(0.5) * k);
  }
  template <class S> S derivative(S d) const {
    const S k = static_cast<S>(delta);
    return d > k ? k : (d < -k ? -k : d);
  }
};

/// The loss that AgentParameters::loss names (squared or Huber), chosen at construction.
struct ConfiguredLoss {
  LossKind kind = LossKind::squared;
  HuberLoss huber;
  ConfiguredLoss() = default;
  explicit ConfiguredLoss(const AgentParameters& p)
      : kind(p.loss), huber(p.loss == LossKind::huber ? HuberLoss(p) : HuberLoss()) {}
  explicit ConfiguredLoss(const ValidParameters& p)
      : kind(p->loss), huber(p->loss == LossKind::huber ? HuberLoss(p) : HuberLoss()) {}
  template <class S> S value(S d) const {
    return kind == LossKind::huber ? huber.value(d) : SquaredLoss().value(d);
  }
  template <class S> S derivative(S d) const {
    return kind == LossKind::huber ? huber.derivative(d) : SquaredLoss().derivative(d);
  }
};

static_assert(TargetRule<PlainTarget> && TargetRule<DoubleTarget>);
static_assert(LossPolicy<SquaredLoss> && LossPolicy<HuberLoss> && LossPolicy<ConfiguredLoss>);

/// What the targets need besides the Q matrices, as flat views (row r = b*N + n).
template <class Scalar>
struct TdBatch {
  int graphs = 0;
  int nodes = 0;
  std::span<const std::int32_t> actions;    ///< graphs*nodes, read where mask = 1
  std::span<const Scalar> rewards;          ///< graphs
  /// graphs*nodes, or empty: a reward per slot, used instead of `rewards` when given.
  std::span<const Scalar> agent_rewards;
  std::span<const std::uint8_t> done;       ///< graphs
  std::span<const std::uint8_t> mask;       ///< graphs*nodes: present in s
  std::span<const std::uint8_t> next_mask;  ///< graphs*nodes: present in s'
  Scalar gamma = Scalar(0.9);
  /// graphs*nodes, or empty: each row's bootstrap discount used instead of γ (n-step: γ^m,
  /// 0 for no bootstrap).
  std::span<const Scalar> discounts;

  void check(Eigen::Index q_rows, int num_actions) const {
    const auto rows = static_cast<std::size_t>(graphs) * static_cast<std::size_t>(nodes);
    if (static_cast<std::size_t>(q_rows) != rows || actions.size() != rows ||
        mask.size() != rows || next_mask.size() != rows ||
        rewards.size() != static_cast<std::size_t>(graphs) ||
        (!agent_rewards.empty() && agent_rewards.size() != rows) ||
        (!discounts.empty() && discounts.size() != rows) ||
        done.size() != static_cast<std::size_t>(graphs)) {
      throw std::invalid_argument(
          "TdBatch: sizes disagree: Q rows " + std::to_string(q_rows) + ", expected graphs*nodes = " +
          std::to_string(rows) + "; actions " + std::to_string(actions.size()) + ", masks " +
          std::to_string(mask.size()) + "/" + std::to_string(next_mask.size()) + ", rewards " +
          std::to_string(rewards.size()) + " (per slot " + std::to_string(agent_rewards.size()) +
          "), done " + std::to_string(done.size()) + ", discounts " + std::to_string(discounts.size()));
    }
    for (std::size_t r = 0; r < rows; ++r) {
      if (mask[r] != 0 && (actions[r] < 0 || actions[r] >= num_actions)) {
        throw std::invalid_argument("TdBatch: action " + std::to_string(actions[r]) + " at row " +
                                    std::to_string(r) + ", expected 0.." +
                                    std::to_string(num_actions - 1));
      }
    }
  }
};

/// y for every row (0 where mask(s) = 0). `q_next_online` is read only by rules that use it;
/// pass q_next_target again otherwise.
template <TargetRule Rule, class QMatrix, class Scalar>
void compute_targets(const QMatrix& q_next_target, const QMatrix& q_next_online,
                     const TdBatch<Scalar>& batch, std::span<Scalar> targets) {
  batch.check(q_next_target.rows(), static_cast<int>(q_next_target.cols()));
  for (int b = 0; b < batch.graphs; ++b) {
    const Scalar continuing = batch.done[b] != 0 ? Scalar(0) : Scalar(1);
    for (int n = 0; n < batch.nodes; ++n) {
      const int r = b * batch.nodes + n;
      if (batch.mask[r] == 0) {
        targets[r] = Scalar(0);
        continue;
      }
      Scalar y = batch.agent_rewards.empty() ? batch.rewards[b] : batch.agent_rewards[r];
      if (continuing != Scalar(0) && batch.next_mask[r] != 0) {
        if (batch.discounts.empty()) {
          y += batch.gamma * Rule::bootstrap(q_next_target.row(r), q_next_online.row(r));
        } else if (batch.discounts[r] != Scalar(0)) {
          y += batch.discounts[r] * Rule::bootstrap(q_next_target.row(r), q_next_online.row(r));
        }
      }
      targets[r] = y;
    }
  }
}

/// Mean loss over the slots present in s; writes dL/dQ into dq (same shape as q; a matrix
/// or a block such as dq.topRows(rows)). `weights`: one per graph, or empty (all 1): each
/// graph's terms of the loss and of dL/dQ are scaled by its weight.
template <LossPolicy Loss, class QMatrix, class DqMatrix, class Scalar>
Scalar td_loss(const Loss& loss, const QMatrix& q, std::span<const Scalar> targets,
               const TdBatch<Scalar>& batch, DqMatrix&& dq, std::span<const Scalar> weights = {}) {
  batch.check(q.rows(), static_cast<int>(q.cols()));
  if (!weights.empty() && weights.size() != static_cast<std::size_t>(batch.graphs)) {
    throw std::invalid_argument("td_loss: " + std::to_string(weights.size()) + " weights, expected one per graph (" +
                                std::to_string(batch.graphs) + ")");
  }
  dq.setZero();
  int present = 0;
  for (std::size_t r = 0; r < batch.mask.size(); ++r) present += batch.mask[r] != 0;
  if (present == 0) return Scalar(0);
  const Scalar scale = Scalar(1) / static_cast<Scalar>(present);
  Scalar total = 0;
  for (Eigen::Index r = 0; r < q.rows(); ++r) {
    if (batch.mask[static_cast<std::size_t>(r)] == 0) continue;
    const int a = batch.actions[static_cast<std::size_t>(r)];
    const Scalar delta = q(r, a) - targets[static_cast<std::size_t>(r)];
    if (weights.empty()) {
      total += loss.value(delta);
      dq(r, a) = loss.derivative(delta) * scale;
    } else {
      const Scalar w = weights[static_cast<std::size_t>(r / batch.nodes)];
      total += w * loss.value(delta);
      dq(r, a) = w * loss.derivative(delta) * scale;
    }
  }
  return total * scale;
}

}  // namespace grl
