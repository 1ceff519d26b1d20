#pragma once
// The environment concept: what the agent and every trainer rely on. The SUMO-free graph
// environments in this folder and the libsumo ramp adapter (grl/sumo) satisfy it.

#include <grl/graph/observation.hpp>

#include <concepts>
#include <cstdint>

namespace grl {

/// Outcome of one environment step. One reward shared by all agents (the ramp scenario's).
struct StepResult {
  double reward = 0.0;
  /// Terminal: every agent has left. Ends bootstrapping.
  bool done = false;
  /// The horizon was reached without a terminal state: the episode stops, but the last
  /// state is not terminal, so targets still bootstrap from it.
  bool truncated = false;
};

/// A multi-agent graph environment with N node slots, F features and A actions per agent.
///
/// Protocol: `reset(seed)` starts an episode and returns the first observation;
/// `step(actions)` applies one action per slot whose mask is 1, advances and returns the
/// reward; `observation()` is then the next state. Observations are owned by the
/// environment and stay valid until the next `reset` or `step`.
template <class E>
concept GraphEnvironment = requires(E& env, const E& cenv, std::uint64_t seed,
                                    const typename E::actions_type& actions) {
  typename E::observation_type;
  typename E::actions_type;
  requires std::same_as<typename E::observation_type,
                        GraphObservation<E::num_nodes, E::num_features,
                                         typename E::observation_type::scalar_type>>;
  requires std::same_as<typename E::actions_type, ActionVector<E::num_nodes>>;
  requires E::num_actions > 0;
  { env.reset(seed) } -> std::same_as<const typename E::observation_type&>;
  { env.step(actions) } -> std::same_as<StepResult>;
  { cenv.observation() } -> std::same_as<const typename E::observation_type&>;
};

}  // namespace grl
