#pragma once
// The agent's hyper-parameters in one struct with the paper's values (Table III; where the
// paper is silent, the reference code's). Override by deriving or by assignment:
//   struct MyParams : grl::AgentParameters { MyParams() { gamma = 0.99; } };

#include <cstdint>

namespace grl {

enum class LossKind : std::uint8_t { squared, huber };
enum class ExplorationMode : std::uint8_t {
  joint,     ///< the reference's: with probability ε the whole action vector is random
  per_agent  ///< each agent draws its own ε coin
};

struct AgentParameters {
  // Optimiser (Adam).
  double learning_rate = 1e-4;
  double adam_beta1 = 0.9;
  double adam_beta2 = 0.999;
  double adam_epsilon = 1e-4;  ///< the reference code's (pfrl) value

  // Targets and loss.
  double gamma = 0.9;
  LossKind loss = LossKind::squared;  ///< the paper's squared TD error; huber is pfrl's
  double huber_delta = 1.0;

  // Replay.
  std::int64_t batch_size = 32;
  std::int64_t replay_capacity = 1'000'000;
  /// Updates start once the replay holds this many transitions. The paper is silent; the
  /// reference's logged curves (docs/reference) show no loss before the 20000 random
  /// steps are over, so learning starts with the ε-greedy phase.
  std::int64_t replay_start_size = 20'000;

  // Schedule, counted in agent steps (one act per environment step).
  std::int64_t update_interval = 10;
  std::int64_t target_update_interval = 1000;
  /// Soft target update θ' ← τθ + (1−τ)θ' every target_update_interval steps; 1 = hard copy.
  double target_update_tau = 0.01;

  // Exploration: uniform random actions for the first random_steps steps, then ε-greedy
  // with ε going linearly from epsilon_start to epsilon_end over epsilon_decay_steps
  // (equal values, the default, give the reference's constant ε = 0.3).
  std::int64_t random_steps = 20'000;
  double epsilon_start = 0.3;
  double epsilon_end = 0.3;
  std::int64_t epsilon_decay_steps = 0;
  ExplorationMode exploration = ExplorationMode::joint;

  std::uint64_t seed = 1;
};

/// The reference code's values where they differ from the paper (docs/semantics.md).
inline AgentParameters reference_code_parameters(bool plain_dqn) {
  AgentParameters p;
  p.learning_rate = 1e-3;
  p.gamma = plain_dqn ? 0.9 : 0.99;
  return p;
}

}  // namespace grl
