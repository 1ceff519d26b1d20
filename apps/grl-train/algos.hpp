#pragma once
// The --algo values: the four agents of the paper, then the baselines that learn nothing.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace grl::train {

/// rule: LC2013 AVs (on the ramp with their ramp in the route from departure);
/// rule_reference: LC2013 AVs routed by the reference's router (the TorchGRL baseline of the
/// ramp); always_right: every AV requests "right" every step (what the reference code's AVs
/// effectively do); random: uniform random actions every step; passive: every AV requests the
/// scenario's no-op every step (SUMO's car following and no lane change: the no-action policy).
enum class Algo : std::uint8_t { dqn, double_dqn, dueling_dqn, d3qn, rule, rule_reference, always_right, random, passive };

inline constexpr std::array<std::string_view, 9> algo_names{
    "dqn", "double_dqn", "dueling_dqn", "d3qn", "rule", "rule_reference", "always_right", "random", "passive"};

/// The baselines: nothing learns, no checkpointed network.
constexpr bool is_baseline(Algo a) { return a >= Algo::rule; }
/// The baselines in which SUMO's LC2013, not grl, steers the AVs (actions are ignored).
constexpr bool sumo_steers(Algo a) { return a == Algo::rule || a == Algo::rule_reference; }

inline std::string_view to_string(Algo a) {
  const auto i = static_cast<std::size_t>(a);
  return i < algo_names.size() ? algo_names[i] : std::string_view("unknown");
}

inline std::optional<Algo> parse_algo(std::string_view s) {
  for (std::size_t i = 0; i < algo_names.size(); ++i)
    if (algo_names[i] == s) return static_cast<Algo>(i);
  return std::nullopt;
}

}  // namespace grl::train
