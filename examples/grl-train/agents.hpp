#pragma once
// The one place where an --algo name becomes a compile-time type: the four agents of the
// paper (grl/rl/agents.hpp) for the environment's shape, and the rule-based baseline as a
// policy with the agent's interface, so that it runs through the same loop and logs.

#include "config.hpp"

#include <grl/io/checkpoint.hpp>
#include <grl/rl/agent.hpp>
#include <grl/rl/agents.hpp>

#include <string>
#include <type_traits>
#include <utility>

namespace grl::train {

/// The baseline: SUMO's LC2013 steers the AVs (the environment runs in rule_based mode and
/// ignores actions), so the policy acts "straight", learns nothing and checkpoints nothing.
template <int N, int F>
class RulePolicy {
 public:
  using observation_type = GraphObservation<N, F, float>;
  using actions_type = ActionVector<N>;

  explicit RulePolicy(const AgentParameters& /*unused: nothing to learn*/) {}

  actions_type act(const observation_type& /*s*/, bool /*explore*/ = true) {
    return actions_type::Ones();
  }
  void observe(const observation_type&, const actions_type&, double reward,
               const observation_type&, const StepResult&) {
    ++stats_.steps;
    stats_.total_reward += reward;
  }
  EpisodeStats take_episode_stats() { return std::exchange(stats_, EpisodeStats{}); }
  double epsilon() const { return 0.0; }
  std::string shape_signature() const { return "rule_based"; }
  void write_checkpoint(io::CheckpointWriter&, bool /*with_replay*/) const {}
  void read_checkpoint(const io::CheckpointReader& r) { r.require_shape(shape_signature()); }

 private:
  EpisodeStats stats_;
};

/// Calls `f(std::type_identity<Policy>{})` with the policy type of `algo` for environment
/// `Env`, returning what `f` returns.
template <class Env, class F>
decltype(auto) with_policy(Algo algo, F&& f) {
  constexpr int N = Env::num_nodes, Fe = Env::num_features, A = Env::num_actions;
  switch (algo) {
    case Algo::dqn: return f(std::type_identity<DQNAgent<N, Fe, A>>{});
    case Algo::double_dqn: return f(std::type_identity<DoubleDQNAgent<N, Fe, A>>{});
    case Algo::dueling_dqn: return f(std::type_identity<DuelingDQNAgent<N, Fe, A>>{});
    case Algo::d3qn: return f(std::type_identity<D3QNAgent<N, Fe, A>>{});
    case Algo::rule:
    case Algo::rule_reference: return f(std::type_identity<RulePolicy<N, Fe>>{});
  }
  throw std::logic_error("with_policy: unhandled algorithm");
}

}  // namespace grl::train
