#pragma once
// One scripted episode recorded step by step, for comparing the two SUMO back ends. Included
// by a libsumo and a TraCI translation unit (SUMO's headers allow one API per unit), so this
// header includes neither: it only uses the environment's interface.

#include <grl/sumo/ramp/metrics.hpp>
#include <grl/sumo/ramp/config.hpp>
#include <grl/sumo/ramp/slot_table.hpp>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace grl_test {

struct StepRecord {
  std::vector<float> features;
  std::vector<std::uint8_t> adjacency;
  std::vector<std::uint8_t> mask;
  std::vector<double> agent_rewards;
  std::vector<grl::sumo::CommandStatus> commands;
  double reward = 0.0;
  double time = 0.0;
  bool done = false;
  bool truncated = false;
};

struct EpisodeRecord {
  std::vector<StepRecord> steps;
  grl::sumo::EpisodeMetrics metrics;
  double road_length = 0.0;
  std::string binary;
};

/// Resets `env` with `seed` and steps it with uniform random actions (stream `action_seed`)
/// until the episode ends, recording every step.
template <class Env>
EpisodeRecord record_episode(Env& env, std::uint64_t seed, std::uint32_t action_seed) {
  EpisodeRecord rec;
  rec.binary = env.simulator_binary();
  std::mt19937 rng(action_seed);
  typename Env::actions_type actions = Env::actions_type::Ones();
  env.reset(seed);
  rec.road_length = env.road_length();
  for (;;) {
    for (int i = 0; i < Env::num_nodes; ++i) actions(i) = static_cast<std::int32_t>(rng() % 3);
    const auto r = env.step(actions);
    const auto& o = env.observation();
    StepRecord s;
    s.features.assign(o.features.data(), o.features.data() + o.features.size());
    s.adjacency.assign(o.adjacency.data(), o.adjacency.data() + o.adjacency.size());
    s.mask.assign(o.mask.data(), o.mask.data() + o.mask.size());
    s.agent_rewards.assign(env.agent_rewards().data(), env.agent_rewards().data() + env.agent_rewards().size());
    s.commands.assign(env.slots().command.begin(), env.slots().command.end());
    s.reward = r.reward;
    s.time = env.simulation_time();
    s.done = r.done;
    s.truncated = r.truncated;
    rec.steps.push_back(std::move(s));
    if (r.done || r.truncated) break;
  }
  rec.metrics = env.metrics();
  return rec;
}

EpisodeRecord libsumo_episode(const grl::sumo::RampScenarioConfig& config, std::uint64_t seed, std::uint32_t action_seed);
EpisodeRecord traci_episode(const grl::sumo::RampScenarioConfig& config, std::uint64_t seed, std::uint32_t action_seed);
/// On grl::sumo::Switched, with whatever tables the caller provided (plain sumo, no GUI, unless
/// `gui`): the episode, or the environment's exception.
EpisodeRecord switched_episode(const grl::sumo::RampScenarioConfig& config, std::uint64_t seed,
                               std::uint32_t action_seed, bool gui = false);

}  // namespace grl_test

namespace grl::sumo {
struct SwitchedCalls;
}

namespace grl_test {

/// The two APIs' call tables for grl::sumo::Switched, each from its own unit.
const grl::sumo::SwitchedCalls& libsumo_calls();
const grl::sumo::SwitchedCalls& traci_calls();

}  // namespace grl_test
