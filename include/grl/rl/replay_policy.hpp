#pragma once
// The agent's replay policy, chosen at compile time like the target rule: how a batch is
// drawn from the replay. UniformReplay is the paper's (and the default); PrioritizedReplay is
// proportional prioritized replay (Schaul et al. 2016) with AgentParameters' priority_alpha,
// priority_beta, priority_beta_steps and priority_epsilon (replay/prioritized.hpp).

#include <grl/replay/prioritized.hpp>
#include <grl/rl/parameters.hpp>

#include <concepts>
#include <span>
#include <utility>

namespace grl {

struct UniformReplay {
  static constexpr const char* name = "uniform";
  template <int N, int F, class Scalar>
  using sampler = UniformSampler<N, F, Scalar>;
  template <int N, int F, class Scalar>
  static sampler<N, F, Scalar> make(const AgentParameters&) {
    return {};
  }
};

struct PrioritizedReplay {
  static constexpr const char* name = "prioritized";
  template <int N, int F, class Scalar>
  using sampler = PrioritizedSampler<N, F, Scalar>;
  template <int N, int F, class Scalar>
  static sampler<N, F, Scalar> make(const AgentParameters& p) {
    return sampler<N, F, Scalar>(p.replay_capacity, priority_options(p));
  }
};

/// A replay policy: a `name` (checkpoints record whether priorities are kept) and a sampler
/// template built from the agent's parameters, with the interface of UniformSampler: the
/// agent draws a batch, asks the sampler for its importance weights (none: all 1) and hands
/// back each transition's TD error (update_priorities), whatever the policy.
template <class R>
concept ReplayPolicy = requires(const AgentParameters& p, typename R::template sampler<2, 2, float>& s,
                                const ReplayBuffer<2, 2, float>& buffer, Rng& rng, ReplaySample<2, 2, float>& out) {
  { R::name } -> std::convertible_to<const char*>;
  { R::template make<2, 2, float>(p) } -> std::same_as<typename R::template sampler<2, 2, float>>;
  { R::template sampler<2, 2, float>::prioritized } -> std::convertible_to<bool>;
  s.after_push(buffer);
  s.draw(buffer, rng, out, std::int64_t{0});
  { std::as_const(s).weights(out, 1) } -> std::convertible_to<std::span<const float>>;
  s.update_priorities(std::span<const std::int64_t>{}, std::span<const double>{});
  s.clear();
};

static_assert(ReplayPolicy<UniformReplay> && ReplayPolicy<PrioritizedReplay>);

}  // namespace grl
