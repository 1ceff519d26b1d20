#pragma once
// The DQN-family agent: one Q-network shared by all AV slots (the paper's parameter
// sharing), a forward-only target network, a target rule, a loss, Adam, replay (uniform or
// prioritized, with one-step or n-step returns) and exploration, all chosen at compile time
// and configured by AgentParameters.
//
// Protocol per environment step: a = act(s); (r, done, truncated) = env.step(a);
// observe(s, a, r, s', result). observe() stores the transition, runs an update every
// update_interval steps once the replay holds replay_start_size transitions, and syncs the
// target network (soft with τ, hard for τ = 1) every target_update_interval steps. Steps are
// counted by observe(); exploring act() uses that count for the random phase and ε.
// Same parameters and seed → bit-identical actions, losses and weights. act() and update()
// allocate nothing once constructed (tests/rl/test_agent_nomalloc.cpp).
//
// References: DQN, Mnih et al. 2015; Double DQN, van Hasselt et al. 2016; Dueling, Wang et
// al. 2016 (the head lives in the network); prioritized replay, Schaul et al. 2016; n-step
// returns, Sutton 1988 (as in Rainbow, Hessel et al. 2018); GRL for mixed traffic, Liu et al.
// (the paper).

#include <grl/env/environment.hpp>
#include <grl/graph/observation.hpp>
#include <grl/nn/optimizer.hpp>
#include <grl/nn/parameters.hpp>
#include <grl/core/rng.hpp>
#include <grl/replay/replay_buffer.hpp>
#include <grl/rl/exploration.hpp>
#include <grl/rl/parameters.hpp>
#include <grl/rl/replay_policy.hpp>
#include <grl/rl/targets.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace grl {

struct AgentPersistence;

/// What the agent needs from a Q-network (GraphQNetwork satisfies it).
template <class T>
concept QNetwork =
    requires {
      { T::num_nodes } -> std::convertible_to<int>;
      { T::num_features } -> std::convertible_to<int>;
      { T::num_actions } -> std::convertible_to<int>;
      typename T::scalar_type;
      typename T::batch_type;
      typename T::q_matrix;
      typename T::inference_type;
    } && std::constructible_from<T, int, std::uint64_t> &&
    // The network builds its batches: only it knows which form of Â (dense, CSR) it reads.
    requires(int max_graphs) {
      { T::make_batch(max_graphs) } -> std::same_as<typename T::batch_type>;
    } &&
    std::constructible_from<typename T::inference_type, const T&> &&
    requires(T& net, const T& cnet, typename T::inference_type& target,
             const typename T::batch_type& batch, const typename T::q_matrix& dq) {
      { net.forward(batch) } -> std::same_as<const typename T::q_matrix&>;
      net.backward(dq);
      { net.parameters() } -> std::same_as<std::span<typename T::scalar_type>>;
      { net.gradients() } -> std::same_as<std::span<typename T::scalar_type>>;
      { cnet.shape_signature() } -> std::convertible_to<std::string>;
      { target.forward(batch) } -> std::same_as<const typename T::q_matrix&>;
      { target.parameters() } -> std::same_as<std::span<typename T::scalar_type>>;
    };

/// Statistics accumulated since the last take_episode_stats().
struct EpisodeStats {
  std::int64_t steps = 0;    ///< observe() calls
  std::int64_t updates = 0;  ///< gradient steps
  double total_reward = 0;   ///< sum of observed rewards
  /// Mean loss of the updates; NaN when there was none.
  double mean_loss = std::numeric_limits<double>::quiet_NaN();
  /// Mean over act() calls and present AV slots of max_a Q; NaN when no AV acted.
  double average_q = std::numeric_limits<double>::quiet_NaN();
};

/// The agent's counters: its steps and updates, and the sums behind EpisodeStats since the
/// last take_episode_stats(). Checkpoints hold them in the order of for_each.
struct AgentCounters {
  std::int64_t steps = 0;            ///< observe() calls
  std::int64_t updates = 0;          ///< gradient steps
  std::int64_t episode_steps = 0;    ///< observe() calls of the current accumulation
  std::int64_t episode_updates = 0;  ///< gradient steps of the current accumulation
  std::int64_t q_count = 0;          ///< present AV slots over its act() calls
  double episode_reward = 0;         ///< sum of its observed rewards
  double loss_sum = 0;               ///< sum of its losses
  double q_sum = 0;                  ///< sum of max_a Q over its present AV slots

  /// f(name, counter) for each counter, in checkpoint order (`Self` an AgentCounters, const or not).
  template <class Self, class F>
    requires std::same_as<std::remove_const_t<Self>, AgentCounters>
  static void for_each(Self& c, F&& f) {
    f("steps", c.steps);
    f("updates", c.updates);
    f("episode steps", c.episode_steps);
    f("episode updates", c.episode_updates);
    f("q count", c.q_count);
    f("episode reward", c.episode_reward);
    f("loss sum", c.loss_sum);
    f("q sum", c.q_sum);
  }
};

/// @tparam Network  a QNetwork (GraphQNetwork with PlainHead or DuelingHead, or your own)
/// @tparam Target   PlainTarget or DoubleTarget (any TargetRule)
/// @tparam Loss     ConfiguredLoss (AgentParameters::loss), SquaredLoss, HuberLoss, ...
/// @tparam Replay   UniformReplay or PrioritizedReplay (any ReplayPolicy)
template <QNetwork Network, TargetRule Target = PlainTarget, LossPolicy Loss = ConfiguredLoss,
          ReplayPolicy Replay = UniformReplay>
class Agent {
 public:
  static constexpr int num_nodes = Network::num_nodes;
  static constexpr int num_features = Network::num_features;
  static constexpr int num_actions = Network::num_actions;
  using network_type = Network;
  using target_network_type = typename Network::inference_type;
  using target_rule = Target;
  using loss_type = Loss;
  using scalar_type = typename Network::scalar_type;
  using q_matrix = typename Network::q_matrix;
  using observation_type = GraphObservation<num_nodes, num_features, scalar_type>;
  using actions_type = ActionVector<num_nodes>;
  using replay_type = ReplayBuffer<num_nodes, num_features, scalar_type>;
  using replay_policy = Replay;
  using sampler_type = typename Replay::template sampler<num_nodes, num_features, scalar_type>;

  explicit Agent(const AgentParameters& p = {}) : Agent(validated(p)) {}

  /// One action per slot (slots with mask 0 get 1, "straight", and are ignored). explore =
  /// false is greedy and touches neither the random stream nor the counters.
  actions_type act(const observation_type& s, bool explore = true) {
    act_batch_.set_graph(0, s);
    const q_matrix& q = online_.forward(act_batch_);
    actions_type a = actions_type::Ones();
    double q_sum = 0;
    int present = 0;
    for (int n = 0; n < num_nodes; ++n) {
      if (s.mask(n) == 0) continue;
      int best = 0;
      for (int k = 1; k < num_actions; ++k) {
        if (q(n, k) > q(n, best)) best = k;
      }
      a(n) = best;
      q_sum += static_cast<double>(q(n, best));
      ++present;
    }
    if (present > 0) {
      counters_.q_sum += q_sum;
      counters_.q_count += present;
    }
    if (explore) exploration_.apply(counters_.steps, num_actions, s.mask, rng_, a);
    return a;
  }

  /// Records one step; may run an update and a target sync (see the header comment).
  void observe(const observation_type& s, const actions_type& a, double reward,
               const observation_type& s_next, const StepResult& result) {
    replay_.push(s, a, reward, s_next, result.done, result.truncated);
    sampler_.after_push(replay_);
    after_push(reward);
  }

  /// As observe() with a reward per slot: each AV slot's target uses its own reward
  /// (`reward`, e.g. the team total, only feeds the episode statistics).
  template <class Rewards>
    requires(Rewards::SizeAtCompileTime == num_nodes)
  void observe(const observation_type& s, const actions_type& a, double reward, const Rewards& agent_rewards,
               const observation_type& s_next, const StepResult& result) {
    replay_.push(s, a, reward, agent_rewards, s_next, result.done, result.truncated);
    sampler_.after_push(replay_);
    after_push(reward);
  }

  /// One gradient step on a batch sampled from the replay; returns its loss. The loss is
  /// weighted by the replay policy's importance weights (prioritized replay; none for
  /// uniform), and the policy gets each replayed transition's TD error back.
  double update() {
    const int b = static_cast<int>(params_.batch_size);
    const Eigen::Index rows = static_cast<Eigen::Index>(b) * num_nodes;
    const NStep n_step{static_cast<int>(params_.n_step), params_.gamma};
    sampler_.draw(replay_, rng_, sample_, counters_.steps);
    for (int i = 0; i < b; ++i) replay_.load_sample(sample_.indices[static_cast<std::size_t>(i)], sample_, i, n_step);
    for (int i = 0; i < b; ++i) {
      batch_s_.set_graph(i, sample_.states[i]);
      batch_next_.set_graph(i, sample_.next_states[i]);
      for (int n = 0; n < num_nodes; ++n) {
        const auto r = static_cast<std::size_t>(i * num_nodes + n);
        td_actions_[r] = sample_.actions[i](n);
        td_mask_[r] = sample_.states[i].mask(n);
        td_next_mask_[r] = sample_.next_states[i].mask(n);
        td_agent_rewards_[r] = sample_.agent_rewards[i](n);
        td_discounts_[r] = discount_for_steps_[sample_.bootstrap_steps[i][static_cast<std::size_t>(n)]];
      }
      td_rewards_[i] = sample_.rewards[i];
      td_done_[i] = sample_.done[i];
    }
    TdBatch<scalar_type> td;
    td.graphs = b;
    td.nodes = num_nodes;
    td.actions = td_actions_;
    td.rewards = td_rewards_;
    td.agent_rewards = td_agent_rewards_;
    td.done = td_done_;
    td.mask = td_mask_;
    td.next_mask = td_next_mask_;
    td.discounts = td_discounts_;  // γ^m per row, one-step returns included (m = 1)

    // Q(s') of the online network first: the forward on s below overwrites its output, and
    // backward() needs that forward on s to be the last one.
    const q_matrix& q_next_target = target_.forward(batch_next_);
    if constexpr (Target::uses_online_next) {
      const q_matrix& q_next_online = online_.forward(batch_next_);
      compute_targets<Target>(q_next_target.topRows(rows), q_next_online.topRows(rows), td,
                              std::span<scalar_type>(td_targets_));
    } else {
      compute_targets<Target>(q_next_target.topRows(rows), q_next_target.topRows(rows), td,
                              std::span<scalar_type>(td_targets_));
    }
    const q_matrix& q = online_.forward(batch_s_);
    const scalar_type loss = td_loss(loss_, q.topRows(rows), std::span<const scalar_type>(td_targets_), td,
                                     dq_.topRows(rows), sampler_.weights(sample_, b));
    // A transition's |δ| is the largest over its present AV slots: a surprise of one AV (a
    // collision, an exit) is not diluted by the number of AVs on the road (docs/semantics.md).
    for (int i = 0; i < b; ++i) {
      double largest = 0.0;
      for (int n = 0; n < num_nodes; ++n) {
        const auto r = static_cast<std::size_t>(i * num_nodes + n);
        if (td_mask_[r] == 0) continue;
        const double delta = static_cast<double>(q(static_cast<Eigen::Index>(r), td_actions_[r])) -
                             static_cast<double>(td_targets_[r]);
        largest = std::max(largest, std::abs(delta));
      }
      td_errors_[static_cast<std::size_t>(i)] = largest;
    }
    sampler_.update_priorities(std::span<const std::int64_t>(sample_.indices).first(static_cast<std::size_t>(b)),
                               td_errors_);
    online_.backward(dq_);
    adam_.step(online_.parameters(), online_.gradients());
    ++counters_.updates;
    ++counters_.episode_updates;
    counters_.loss_sum += static_cast<double>(loss);
    return static_cast<double>(loss);
  }

  /// θ' ← τθ + (1 − τ)θ' (a plain copy for τ = 1).
  void sync_target() {
    if (params_.target_update_tau >= 1.0) {
      copy_parameters<scalar_type>(target_.parameters(), online_.parameters());
    } else {
      soft_update<scalar_type>(target_.parameters(), online_.parameters(), params_.target_update_tau);
    }
  }

  /// Statistics since the last call (or construction), then starts a new accumulation.
  EpisodeStats take_episode_stats() {
    AgentCounters& c = counters_;
    EpisodeStats s;
    s.steps = c.episode_steps;
    s.updates = c.episode_updates;
    s.total_reward = c.episode_reward;
    if (c.episode_updates > 0) s.mean_loss = c.loss_sum / static_cast<double>(c.episode_updates);
    if (c.q_count > 0) s.average_q = c.q_sum / static_cast<double>(c.q_count);
    c = AgentCounters{c.steps, c.updates};
    return s;
  }

  /// Q of the online network for one graph: rows 0..N−1 (0 for masked slots).
  const q_matrix& q_values(const observation_type& s) {
    act_batch_.set_graph(0, s);
    return online_.forward(act_batch_);
  }

  /// ε that an exploring act() would use now (1 during the random phase).
  double epsilon() const { return exploration_.epsilon(counters_.steps); }
  std::int64_t steps() const { return counters_.steps; }
  std::int64_t updates() const { return counters_.updates; }
  const AgentParameters& parameters() const { return params_; }
  Network& network() { return online_; }
  target_network_type& target_network() { return target_; }
  const replay_type& replay() const { return replay_; }
  const sampler_type& sampler() const { return sampler_; }
  std::string shape_signature() const { return online_.shape_signature(); }

 private:
  friend struct AgentPersistence;  // checkpoints (rl/agent_checkpoint.hpp) read and restore the state

  // The parameters validated once, for every part of the agent.
  explicit Agent(const ValidParameters& p)
      : params_(p.get()),
        online_(static_cast<int>(p->batch_size), p->seed),
        target_(online_),
        adam_(online_.parameters().size(), adam_options(p)),
        loss_(p),
        exploration_(p),
        replay_(p->replay_capacity),
        sampler_(Replay::template make<num_nodes, num_features, scalar_type>(p)),
        rng_(p->seed ^ 0x5eed0f0a9e7u),
        act_batch_(Network::make_batch(1)),
        batch_s_(Network::make_batch(static_cast<int>(p->batch_size))),
        batch_next_(Network::make_batch(static_cast<int>(p->batch_size))),
        sample_(static_cast<int>(p->batch_size)),
        dq_(q_matrix::Zero(static_cast<Eigen::Index>(p->batch_size) * num_nodes, num_actions)) {
    const auto rows = static_cast<std::size_t>(p->batch_size) * num_nodes;
    td_actions_.assign(rows, 0);
    td_mask_.assign(rows, 0);
    td_next_mask_.assign(rows, 0);
    td_targets_.assign(rows, scalar_type(0));
    td_agent_rewards_.assign(rows, scalar_type(0));
    td_discounts_.assign(rows, scalar_type(0));
    td_rewards_.assign(static_cast<std::size_t>(p->batch_size), scalar_type(0));
    td_done_.assign(static_cast<std::size_t>(p->batch_size), 0);
    td_errors_.assign(static_cast<std::size_t>(p->batch_size), 0.0);
    // discount_for_steps_[m] = γ^m (in double, as the replay discounts the rewards), and 0 for
    // m = 0: no bootstrap.
    discount_for_steps_.assign(static_cast<std::size_t>(p->n_step) + 1, scalar_type(0));
    double g = 1.0;
    for (std::size_t m = 1; m < discount_for_steps_.size(); ++m) {
      g *= p->gamma;
      discount_for_steps_[m] = static_cast<scalar_type>(g);
    }
  }

  /// The bookkeeping of observe(): counters, then an update and a target sync when due.
  void after_push(double reward) {
    ++counters_.steps;
    ++counters_.episode_steps;
    counters_.episode_reward += reward;
    if (replay_.size() >= params_.replay_start_size && counters_.steps % params_.update_interval == 0) {
      update();
    }
    if (counters_.steps % params_.target_update_interval == 0) sync_target();
  }

  AgentParameters params_;
  Network online_;
  target_network_type target_;
  Adam<scalar_type> adam_;
  Loss loss_;
  Exploration exploration_;
  replay_type replay_;
  sampler_type sampler_;
  Rng rng_;
  typename Network::batch_type act_batch_, batch_s_, batch_next_;
  ReplaySample<num_nodes, num_features, scalar_type> sample_;
  q_matrix dq_;
  std::vector<std::int32_t> td_actions_;
  std::vector<std::uint8_t> td_mask_, td_next_mask_, td_done_;
  std::vector<scalar_type> td_targets_, td_rewards_, td_agent_rewards_;
  std::vector<scalar_type> td_discounts_;       // γ^m of each row's bootstrap, 0 for none
  std::vector<scalar_type> discount_for_steps_;  // γ^m for m = 0..n_step (γ^0 → 0: no bootstrap)
  std::vector<double> td_errors_;               // each transition's |δ|, for the replay policy

  AgentCounters counters_;
};

}  // namespace grl
