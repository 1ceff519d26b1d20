#pragma once
// What grl-train's loop needs of an environment and a policy, as concepts: a type that lacks
// a piece is refused where TrainLoop is named, not deep inside it.

#include <grl/io/checkpoint.hpp>
#include <grl/rl/agent.hpp>
#include <grl/rl/episode.hpp>

#include <concepts>
#include <cstdint>
#include <string>
#include <vector>

namespace grl::train {

/// What the loop logs besides the reward, and needs for per-AV rewards: the step's four
/// reward terms, the episode's metrics and each slot's reward share (RampEnvironment).
template <class E>
concept InstrumentedEnvironment = AgentRewardEnvironment<E> && requires(const E& e) {
  { e.reward_terms().intention } -> std::convertible_to<double>;
  { e.reward_terms().average_speed } -> std::convertible_to<double>;
  { e.reward_terms().lane_change } -> std::convertible_to<double>;
  { e.reward_terms().collision } -> std::convertible_to<double>;
  { e.metrics().steps } -> std::convertible_to<std::int64_t>;
  { e.metrics().own_ramp_exits } -> std::convertible_to<std::int64_t>;
  { e.metrics().wrong_exits() } -> std::convertible_to<std::int64_t>;
  { e.metrics().collisions } -> std::convertible_to<std::int64_t>;
  { e.metrics().actions_total() } -> std::convertible_to<long>;
  { e.metrics().commands_blocked } -> std::convertible_to<std::int64_t>;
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
