#pragma once
// What grl-train's loop needs of an environment and a policy, as concepts: a type that lacks
// a piece is refused where TrainLoop is named, not deep inside it.

#include <grl/io/checkpoint.hpp>
#include <grl/rl/agent.hpp>
#include <grl/rl/episode.hpp>

#include <concepts>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace grl::train {

/// What the loop logs besides the reward, and needs for per-AV rewards: a scenario
/// environment (grl/sumo/scenario_environment.hpp) whose reward terms and metrics name their
/// columns (for_each_term, for_each_metric), and each slot's reward share.
template <class E>
concept InstrumentedEnvironment = AgentRewardEnvironment<E> && requires(const E& e) {
  typename E::scenario_type;
  typename E::config_type;
  { e.reward_terms().total } -> std::convertible_to<double>;
  { e.metrics().steps } -> std::convertible_to<std::int64_t>;
  for_each_term(e.reward_terms(), [](std::string_view, double) {});
  for_each_metric(e.metrics(), [](std::string_view, const auto&) {});
  // For --trajectories: who is in a slot, what became of its command, SUMO's clock, and
  // per-episode SUMO options (the FCD output file).
  { e.vehicle_id(0) } -> std::convertible_to<std::string>;
  { e.simulation_time() } -> std::convertible_to<double>;
  e.slots().command;
} && requires(E& e, std::vector<std::string> options) { e.set_episode_options(options); };

/// A policy the loop can train, test and checkpoint: it acts and learns in Env (with per-AV
/// rewards), reports its episode statistics and ε, and has checkpoint sections.
template <class P, class Env>
concept TrainablePolicy =
    AgentRewardPolicy<P, Env> && std::constructible_from<P, const AgentParameters&> &&
    requires(P& p, const P& cp, io::CheckpointWriter& w, const io::CheckpointReader& r) {
      { p.take_episode_stats() } -> std::same_as<EpisodeStats>;
      { cp.epsilon() } -> std::convertible_to<double>;
      { cp.shape_signature() } -> std::convertible_to<std::string>;
      write_checkpoint(w, cp, true);
      read_checkpoint(r, p);
    };

}  // namespace grl::train
