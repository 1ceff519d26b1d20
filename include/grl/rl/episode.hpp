#pragma once
// The episode loop every trainer runs, written once: s = reset(seed); repeat a = act(s);
// r = step(a); observe(s, a, r, s', r) when learning; until done or truncated. Agents and
// rule-based policies run through it (the Policy concept); a hook sees every stage, which is
// where a trainer adds its timing and logging without a loop of its own.
//
//   grl::EpisodeSummary e = grl::learning_episode(agent, env, seed);
//   grl::EpisodeSummary g = grl::greedy_episode(agent, env, seed);  // compiles no learning

#include <grl/env/environment.hpp>

#include <concepts>
#include <cstdint>
#include <stdexcept>

namespace grl {

/// What acts in an environment Env: `act(s, explore)` gives one action per slot. Greedy
/// episodes need no more.
template <class P, class Env>
concept ActingPolicy = GraphEnvironment<Env> && requires(P& p, const typename Env::observation_type& s, bool explore) {
  { p.act(s, explore) } -> std::convertible_to<typename Env::actions_type>;
};

/// What acts in an environment Env and learns from it: in addition, `observe(s, a, r, s',
/// result)` receives the step (a policy that learns nothing ignores it). Agent<...> satisfies
/// it, and so do fixed rules.
template <class P, class Env>
concept Policy = ActingPolicy<P, Env> &&
                 requires(P& p, const typename Env::observation_type& s, const typename Env::actions_type& a,
                          const StepResult& r) { p.observe(s, a, r.reward, s, r); };

/// An environment that also splits each step's reward among the slots (`agent_rewards()`,
/// one value per slot, valid after step()).
template <class Env>
concept AgentRewardEnvironment = GraphEnvironment<Env> && requires(const Env& e) { e.agent_rewards(); };

/// A policy that can learn from one reward per slot (Agent's per-slot observe).
template <class P, class Env>
concept AgentRewardPolicy = Policy<P, Env> && AgentRewardEnvironment<Env> &&
                            requires(P& p, const Env& env, const typename Env::observation_type& s,
                                     const typename Env::actions_type& a, const StepResult& r) {
                              p.observe(s, a, r.reward, env.agent_rewards(), s, r);
                            };

/// Which reward a learning policy observes: the step's shared reward (the paper's team
/// reward) or each slot's own share (the environment's agent_rewards()).
enum class RewardSignal : std::uint8_t { shared, per_agent };

struct EpisodeSummary {
  double total_reward = 0.0;  ///< sum of the shared rewards
  std::int64_t steps = 0;     ///< environment steps
  bool done = false;          ///< ended in a terminal state
  bool truncated = false;     ///< ended at the horizon
};

/// A hook that sees nothing (the default).
struct NoEpisodeHook {};

namespace detail {
template <class Env, class P>
void check_reward_signal(RewardSignal signal) {
  if (signal == RewardSignal::per_agent && !AgentRewardPolicy<P, Env>) {
    throw std::invalid_argument(
        "run_episode: RewardSignal::per_agent needs an environment with agent_rewards() and a policy "
        "that observes one reward per slot");
  }
}

// The loop of both kinds of episode. Learn is a template argument so that a greedy episode
// does not compile the policy's observe (for an agent: its update).
template <bool Learn, class Env, class P, class Hook>
EpisodeSummary episode_loop(P& policy, Env& env, std::uint64_t seed, [[maybe_unused]] RewardSignal signal,
                            Hook& hook) {
  EpisodeSummary summary;
  const typename Env::observation_type* s = &env.reset(seed);
  if constexpr (requires { hook.after_reset(*s); }) hook.after_reset(*s);
  // The environment overwrites its observation in step(): act and observe need the state
  // the action was taken in, so it is kept.
  typename Env::observation_type state = *s;
  for (;;) {
    const typename Env::actions_type a = policy.act(state, Learn);
    if constexpr (requires { hook.after_act(a); }) hook.after_act(a);
    const StepResult r = env.step(a);
    ++summary.steps;
    summary.total_reward += r.reward;
    if constexpr (requires { hook.after_step(r); }) hook.after_step(r);
    if constexpr (Learn) {
      if constexpr (AgentRewardPolicy<P, Env>) {
        if (signal == RewardSignal::per_agent) {
          policy.observe(state, a, r.reward, env.agent_rewards(), env.observation(), r);
        } else {
          policy.observe(state, a, r.reward, env.observation(), r);
        }
      } else {
        policy.observe(state, a, r.reward, env.observation(), r);
      }
      if constexpr (requires { hook.after_observe(); }) hook.after_observe();
    }
    if (r.done || r.truncated) {
      summary.done = r.done;
      summary.truncated = r.truncated;
      return summary;
    }
    state = env.observation();
  }
}
}  // namespace detail

/// One greedy episode from reset(seed): act(s, explore = false) each step, nothing observed,
/// so the policy needs only act. The hook's members are called where present:
///   after_reset(s), after_act(a), after_step(result).
template <GraphEnvironment Env, ActingPolicy<Env> P, class Hook = NoEpisodeHook>
EpisodeSummary greedy_episode(P& policy, Env& env, std::uint64_t seed, Hook&& hook = {}) {
  return detail::episode_loop<false>(policy, env, seed, RewardSignal::shared, hook);
}

/// One learning episode from reset(seed): act(s, explore = true), then observe each step;
/// the hook's after_observe() is called after it. RewardSignal::per_agent needs a policy and
/// environment with per-slot rewards; asking for it otherwise throws std::invalid_argument
/// before the episode starts.
template <GraphEnvironment Env, Policy<Env> P, class Hook = NoEpisodeHook>
EpisodeSummary learning_episode(P& policy, Env& env, std::uint64_t seed, RewardSignal signal = RewardSignal::shared,
                                Hook&& hook = {}) {
  detail::check_reward_signal<Env, P>(signal);
  return detail::episode_loop<true>(policy, env, seed, signal, hook);
}

/// Either kind, chosen at run time: learn = true is learning_episode, false greedy_episode
/// (this compiles both; a program that only evaluates calls greedy_episode).
template <GraphEnvironment Env, Policy<Env> P, class Hook = NoEpisodeHook>
EpisodeSummary run_episode(P& policy, Env& env, std::uint64_t seed, bool learn,
                           RewardSignal signal = RewardSignal::shared, Hook&& hook = {}) {
  detail::check_reward_signal<Env, P>(signal);
  if (learn) return detail::episode_loop<true>(policy, env, seed, signal, hook);
  return detail::episode_loop<false>(policy, env, seed, signal, hook);
}

}  // namespace grl
