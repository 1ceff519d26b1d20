#pragma once
// What grl-train does with the agents of one network (train, --eval, --export), one
// instantiation per network, each compiled in a translation unit of its own
// (network_gcn.cpp, network_gcn_self_loops.cpp, network_gat.cpp, network_sage.cpp): the 32
// agent types of all networks in one TU would take minutes to compile and could not build
// in parallel. The definitions are shared templates (run.hpp, export_npz.hpp); the
// `extern template` lines keep every other TU from instantiating them again.

#include "config.hpp"

#include <grl/io/checkpoint.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <type_traits>

namespace grl::train {

/// The networks grl-train compiles agents for: the configuration's graph_layer, with gcn split
/// by architecture (reference: grl::ReferenceArchitecture, self_loops:
/// grl::SelfLoopArchitecture; gat: grl::GatArchitecture; sage: grl::SageArchitecture).
enum class AgentNetwork : std::uint8_t { gcn, gcn_self_loops, gat, sage };
inline constexpr std::array<std::string_view, 4> agent_network_names{"gcn", "gcn_self_loops", "gat", "sage"};

/// The network whose translation unit runs `cfg`. The baselines have none: they run with gcn's.
constexpr AgentNetwork agent_network(const TrainConfig& cfg) {
  if (is_baseline(cfg.algo)) return AgentNetwork::gcn;
  switch (cfg.graph_layer) {
    case GraphLayer::gat: return AgentNetwork::gat;
    case GraphLayer::sage: return AgentNetwork::sage;
    default:
      return cfg.architecture == NetworkArchitecture::self_loops ? AgentNetwork::gcn_self_loops : AgentNetwork::gcn;
  }
}

struct RunOptions;

template <AgentNetwork Net>
struct NetworkRuns {
  /// A training run (new or resumed); returns the exit status (run.hpp).
  static int train(const TrainConfig& cfg, const RunOptions& opts);
  /// --eval of `checkpoint` (empty: a baseline) into opts.out; returns the exit status (run.hpp).
  static int eval(const TrainConfig& cfg, const RunOptions& opts, const std::filesystem::path& checkpoint);
  /// --export: the online network in `reader` as the .npz `npz` (export_npz.hpp).
  static void export_network(const TrainConfig& cfg, const io::CheckpointReader& reader,
                             const std::filesystem::path& checkpoint, const std::filesystem::path& config_path,
                             const std::filesystem::path& npz, bool quiet);
};

extern template struct NetworkRuns<AgentNetwork::gcn>;
extern template struct NetworkRuns<AgentNetwork::gcn_self_loops>;
extern template struct NetworkRuns<AgentNetwork::gat>;
extern template struct NetworkRuns<AgentNetwork::sage>;

/// Calls `f(std::integral_constant<AgentNetwork, Net>{})` for the network of `cfg`.
template <class F>
decltype(auto) with_agent_network(const TrainConfig& cfg, F&& f) {
  switch (agent_network(cfg)) {
    case AgentNetwork::gcn_self_loops:
      return f(std::integral_constant<AgentNetwork, AgentNetwork::gcn_self_loops>{});
    case AgentNetwork::gat: return f(std::integral_constant<AgentNetwork, AgentNetwork::gat>{});
    case AgentNetwork::sage: return f(std::integral_constant<AgentNetwork, AgentNetwork::sage>{});
    default: return f(std::integral_constant<AgentNetwork, AgentNetwork::gcn>{});
  }
}

}  // namespace grl::train
