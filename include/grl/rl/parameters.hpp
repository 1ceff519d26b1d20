#pragma once
// The agent's hyper-parameters in one struct with the paper's values (Table III; where the
// paper is silent, the reference code's). Override by deriving or by assignment:
//   struct MyParams : grl::AgentParameters { MyParams() { gamma = 0.99; } };

#include <grl/core/fields.hpp>
#include <grl/nn/optimizer.hpp>
#include <grl/replay/priority_options.hpp>

#include <array>
#include <concepts>
#include <type_traits>
#include <cstdint>
#include <string>
#include <string_view>

namespace grl {

enum class LossKind : std::uint8_t { squared, huber };
inline constexpr std::array<std::string_view, 2> loss_kind_names{"squared", "huber"};
enum class ExplorationMode : std::uint8_t {
  joint,     ///< the reference's: with probability ε the whole action vector is random
  per_agent  ///< each agent draws its own ε coin
};
inline constexpr std::array<std::string_view, 2> exploration_mode_names{"joint", "per_agent"};

struct AgentParameters {
  // Optimiser (Adam): AdamOptions' defaults.
  double learning_rate = AdamOptions{}.lr;
  double adam_beta1 = AdamOptions{}.beta1;
  double adam_beta2 = AdamOptions{}.beta2;
  double adam_epsilon = AdamOptions{}.eps;  ///< the reference code's (pfrl) value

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
  /// Returns over up to n steps (1: the one-step target of the paper), formed from the replay
  /// at sample time; cut at done, at the episode's end and at an AV's exit (docs/semantics.md).
  std::int64_t n_step = 1;

  // Prioritized replay (Schaul et al. 2016, proportional); read only by an agent with the
  // PrioritizedReplay policy. PriorityOptions' defaults, Schaul et al.'s values for the
  // proportional variant: α 0.6, β from 0.4 to 1 (there over the whole training, here over
  // priority_beta_steps agent steps).
  double priority_alpha = PriorityOptions{}.alpha;                 ///< P(j) ∝ p_j^α; 0 is uniform
  double priority_beta = PriorityOptions{}.beta;                   ///< importance-sampling exponent β at step 0
  std::int64_t priority_beta_steps = PriorityOptions{}.beta_steps;  ///< β reaches 1 at this agent step (0: β = 1 throughout)
  double priority_epsilon = PriorityOptions{}.epsilon;             ///< p = |δ| + ε: no transition is starved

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

/// The field table of AgentParameters (see grl/core/fields.hpp): every key, member and range,
/// in the order configuration files list them. `epsilon` is ε's start value (the paper's ε is
/// constant: a reader may let it set the end value too). The seed is no field: a run derives
/// it from its own.
template <class Params, class Visitor>
  requires std::same_as<std::remove_const_t<Params>, AgentParameters>
void for_each_field(Params& p, Visitor&& v) {
  using fields::IntRange;
  using fields::Range;
  adam_fields(v, AdamKeys{"learning_rate", "adam_beta1", "adam_beta2", "adam_epsilon"}, p.learning_rate, p.adam_beta1,
              p.adam_beta2, p.adam_epsilon);
  v.real("gamma", p.gamma, Range::unit());
  v.choice("loss", p.loss, loss_kind_names);
  v.real("huber_delta", p.huber_delta, Range::positive());
  v.integer("batch_size", p.batch_size, IntRange{1, std::int64_t{1} << 20});
  v.integer("replay_capacity", p.replay_capacity, IntRange::at_least(2));  // a transition needs two states
  v.integer("replay_start_size", p.replay_start_size, IntRange::at_least(1));
  v.integer("n_step", p.n_step, IntRange{1, 100});
  priority_fields(v, PriorityKeys{"priority_alpha", "priority_beta", "priority_beta_steps", "priority_epsilon"},
                  p.priority_alpha, p.priority_beta, p.priority_beta_steps, p.priority_epsilon);
  v.integer("update_interval", p.update_interval, IntRange::at_least(1));
  v.integer("target_update_interval", p.target_update_interval, IntRange::at_least(1));
  v.real("target_update_tau", p.target_update_tau, Range{0.0, 1.0, true, false});
  v.integer("random_steps", p.random_steps, IntRange::at_least(0));
  v.real("epsilon", p.epsilon_start, Range::unit());
  v.real("epsilon_end", p.epsilon_end, Range::unit());
  v.integer("epsilon_decay_steps", p.epsilon_decay_steps, IntRange::at_least(0));
  v.choice("exploration", p.exploration, exploration_mode_names);
}

/// Throws ParameterError (a std::invalid_argument) naming the first field outside its range,
/// or a pair of fields that cannot go together; returns p otherwise.
inline const AgentParameters& validate(const AgentParameters& p) {
  const fields::RangeCheck check("AgentParameters");
  for_each_field(p, check);
  if (p.batch_size > p.replay_capacity) {
    check.fail("batch_size", std::to_string(p.batch_size),
               "at most replay_capacity (" + std::to_string(p.replay_capacity) + ")");
  }
  // replay_start_size > replay_capacity is allowed: observe() then never updates, for callers
  // that drive update() themselves (benchmarks). A training run refuses it (grl-train).
  return p;
}

class ValidParameters;
inline ValidParameters validated(const AgentParameters& p);

/// AgentParameters that validate() has accepted. The agent hands them to its parts
/// (Exploration, the losses), which validate plain AgentParameters themselves: so the check
/// runs once per agent. Made by validated(); refers to the parameters it was made from.
class ValidParameters {
 public:
  operator const AgentParameters&() const { return p_; }
  const AgentParameters& get() const { return p_; }
  const AgentParameters* operator->() const { return &p_; }

 private:
  explicit ValidParameters(const AgentParameters& p) : p_(p) {}
  friend ValidParameters validated(const AgentParameters& p);
  const AgentParameters& p_;
};

/// validate(p) as ValidParameters.
inline ValidParameters validated(const AgentParameters& p) { return ValidParameters(validate(p)); }

/// Adam's options of the agent (the field table gives both their ranges).
inline AdamOptions adam_options(const AgentParameters& p) {
  return {p.learning_rate, p.adam_beta1, p.adam_beta2, p.adam_epsilon};
}
/// Prioritized replay's options of the agent.
inline PriorityOptions priority_options(const AgentParameters& p) {
  return {p.priority_alpha, p.priority_beta, p.priority_beta_steps, p.priority_epsilon};
}

/// The reference code's values where they differ from the paper (docs/semantics.md).
inline AgentParameters reference_code_parameters(bool plain_dqn) {
  AgentParameters p;
  p.learning_rate = 1e-3;
  p.gamma = plain_dqn ? 0.9 : 0.99;
  return p;
}

}  // namespace grl
