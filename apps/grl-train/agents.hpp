#pragma once
// The one place where an --algo name becomes a compile-time type: the four agents of the
// paper (grl/rl/agents.hpp) for the environment's shape, and the baselines as policies with
// the agent's interface, so that they run through the same loop and logs.

#include "config.hpp"
#include "networks.hpp"

#include <grl/io/checkpoint.hpp>
#include <grl/rl/agent.hpp>
#include <grl/rl/agent_checkpoint.hpp>
#include <grl/rl/agents.hpp>
#include <grl/core/rng.hpp>

#include <cstdint>
#include <span>

#include <string>
#include <type_traits>
#include <utility>

namespace grl::train {

/// What the baselines share: the agent's interface without learning. `observe` only counts.
template <int N, int F>
class BaselinePolicy {
 public:
  using observation_type = GraphObservation<N, F, float>;
  using actions_type = ActionVector<N>;

  void observe(const observation_type&, const actions_type&, double reward,
               const observation_type&, const StepResult&) {
    ++stats_.steps;
    stats_.total_reward += reward;
  }
  template <class Rewards>
  void observe(const observation_type& s, const actions_type& a, double reward, const Rewards& /*per slot*/,
               const observation_type& s_next, const StepResult& result) {
    observe(s, a, reward, s_next, result);
  }
  EpisodeStats take_episode_stats() { return std::exchange(stats_, EpisodeStats{}); }
  double epsilon() const { return 0.0; }

 private:
  EpisodeStats stats_;
};

/// The rule-based baselines: SUMO's LC2013 steers the AVs (the environment runs in a
/// rule_based mode and ignores actions), so the policy acts "straight" and checkpoints nothing.
template <int N, int F>
class RulePolicy : public BaselinePolicy<N, F> {
 public:
  using typename BaselinePolicy<N, F>::observation_type;
  using typename BaselinePolicy<N, F>::actions_type;

  explicit RulePolicy(const AgentParameters& /*unused: nothing to learn*/) {}
  actions_type act(const observation_type& /*s*/, bool /*explore*/ = true) { return actions_type::Ones(); }
  std::string shape_signature() const { return "rule_based"; }
  friend void write_checkpoint(io::CheckpointWriter&, const RulePolicy&, bool /*with_replay*/) {}
  friend void read_checkpoint(const io::CheckpointReader& r, RulePolicy& p) { r.require_shape(p.shape_signature()); }
};

/// Every present AV requests action `Action` every step: always_right (the fixed policy the
/// reference code runs once its random warm-up is over, whatever its network has learnt) and
/// passive (the scenario's no-op: no lane change, no speed command).
template <int N, int F, int Action, FixedString Name>
class ConstantPolicy : public BaselinePolicy<N, F> {
 public:
  using typename BaselinePolicy<N, F>::observation_type;
  using typename BaselinePolicy<N, F>::actions_type;

  explicit ConstantPolicy(const AgentParameters& /*unused: nothing to learn*/) {}
  actions_type act(const observation_type& s, bool /*explore*/ = true) {
    actions_type a = actions_type::Ones();
    for (int n = 0; n < N; ++n)
      if (s.mask(n) != 0) a(n) = Action;
    return a;
  }
  std::string shape_signature() const { return std::string(Name.view()); }
  friend void write_checkpoint(io::CheckpointWriter&, const ConstantPolicy&, bool /*with_replay*/) {}
  friend void read_checkpoint(const io::CheckpointReader& r, ConstantPolicy& p) {
    r.require_shape(p.shape_signature());
  }
};

/// Uniform random actions (of A) for every present AV every step (the agents' random phase,
/// for ever). Its stream is seeded from the run seed and checkpointed, so --resume is exact.
template <int N, int F, int A>
class RandomPolicy : public BaselinePolicy<N, F> {
 public:
  using typename BaselinePolicy<N, F>::observation_type;
  using typename BaselinePolicy<N, F>::actions_type;

  explicit RandomPolicy(const AgentParameters& p) : rng_(p.seed ^ 0x7a2d0f5e3c1b9a87ULL) {}
  actions_type act(const observation_type& s, bool /*explore*/ = true) {
    actions_type a = actions_type::Ones();
    for (int n = 0; n < N; ++n)
      if (s.mask(n) != 0) a(n) = static_cast<std::int32_t>(rng_.below(A));
    return a;
  }
  std::string shape_signature() const { return "random"; }
  friend void write_checkpoint(io::CheckpointWriter& w, const RandomPolicy& p, bool /*with_replay*/) {
    w.section("rng").put(p.rng_);
  }
  friend void read_checkpoint(const io::CheckpointReader& r, RandomPolicy& p) {
    r.require_shape(p.shape_signature());
    Rng rng;
    r.read_exact("rng", std::span<Rng>(&rng, 1));
    p.rng_ = rng;
  }

 private:
  Rng rng_;
};

/// The index of the action called `name` in scenario `S`'s actions; -1 when it has none.
template <class S>
constexpr int action_named(std::string_view name) {
  for (std::size_t i = 0; i < S::action_names.size(); ++i)
    if (S::action_names[i] == name) return static_cast<int>(i);
  return -1;
}

/// Calls `f(std::type_identity<Agent>{})` with the agent type of `algo` (one of the four) on
/// the network architecture `Arch` with the replay policy `Replay`.
template <class Env, class Arch, class Replay, class F>
decltype(auto) with_agent(Algo algo, F&& f) {
  constexpr int N = Env::num_nodes, Fe = Env::num_features, A = Env::num_actions;
  switch (algo) {
    case Algo::dqn: return f(std::type_identity<DQNAgent<N, Fe, A, float, Arch, Replay>>{});
    case Algo::double_dqn: return f(std::type_identity<DoubleDQNAgent<N, Fe, A, float, Arch, Replay>>{});
    case Algo::dueling_dqn: return f(std::type_identity<DuelingDQNAgent<N, Fe, A, float, Arch, Replay>>{});
    case Algo::d3qn: return f(std::type_identity<D3QNAgent<N, Fe, A, float, Arch, Replay>>{});
    default: break;
  }
  throw std::logic_error("with_agent: " + std::string(to_string(algo)) + " is not an agent");
}

template <class Env, class Arch, class F>
decltype(auto) with_replay(Algo algo, ReplayKind replay, F&& f) {
  if (replay == ReplayKind::prioritized) return with_agent<Env, Arch, PrioritizedReplay>(algo, std::forward<F>(f));
  return with_agent<Env, Arch, UniformReplay>(algo, std::forward<F>(f));
}

/// Calls `f(std::type_identity<Policy>{})` with the policy type of `algo` for environment
/// `Env` and the entry `Network` of the network list: one of the four agents on the entry's
/// architecture, drawing its batches as `replay` says, or, for BaselineEntry, a baseline.
/// Returns what `f` returns. Each entry instantiates only its own policies.
template <class Env, class Network, class F>
decltype(auto) with_policy(Algo algo, ReplayKind replay, F&& f) {
  if constexpr (std::is_same_v<Network, BaselineEntry>) {
    using S = typename Env::scenario_type;
    constexpr int N = Env::num_nodes, Fe = Env::num_features;
    constexpr int right = action_named<S>("right");
    switch (algo) {
      case Algo::rule:
      case Algo::rule_reference: return f(std::type_identity<RulePolicy<N, Fe>>{});
      case Algo::always_right:
        if constexpr (right >= 0) return f(std::type_identity<ConstantPolicy<N, Fe, right, "always_right">>{});
        break;
      case Algo::random: return f(std::type_identity<RandomPolicy<N, Fe, Env::num_actions>>{});
      case Algo::passive: return f(std::type_identity<ConstantPolicy<N, Fe, S::no_op_action, "passive">>{});
      default: break;
    }
    throw std::logic_error("with_policy: " + std::string(to_string(algo)) + " is not a baseline of scenario " +
                           std::string(S::name));
  } else {
    return with_replay<Env, typename Network::architecture>(algo, replay, std::forward<F>(f));
  }
}

}  // namespace grl::train
