#pragma once
// grl-train --export CHECKPOINT --npz FILE: the online network of a trained run as a NumPy
// .npz archive (grl/io/npz.hpp), which scripts/load_npz_torch.py loads into an equivalent
// PyTorch module.
//
// The run's config.json (beside the checkpoint) names the agent (`algo`) and the network
// (`graph_layer`, `architecture`); the checkpoint must hold that network (its shape signature) and that
// agent's target rule. Arrays, float32, in PyTorch's nn.Linear orientation (weight Out x In,
// bias Out; made by network_arrays.hpp), named after the blocks of GraphQNetwork's shape
// signature, layers of a block counted from 0 (widths of the reference network):
//
//   encoder.<i>.weight, encoder.<i>.bias      the per-node encoder (F -> 32 -> 32)
//   graph_conv.weight (+ graph_conv.bias)     the graph convolution (no bias in the paper)
//   graph_conv.lin.weight, graph_conv.att_src, graph_conv.att_dst, graph_conv.bias
//                                             ... or graph attention (PyG GATConv's names;
//                                             att_* (1, H, C), lin.weight H*C x In)
//   graph_conv.lin_l.weight, graph_conv.lin_l.bias, graph_conv.lin_r.weight
//                                             ... or GraphSAGE (PyG SAGEConv's names: lin_l
//                                             the neighbours' mean, lin_r the node itself)
//   graph_fc.<i>.weight, graph_fc.<i>.bias    the FC after it
//   policy.<i>.weight, policy.<i>.bias        the policy MLP over [graph block, encoder]
//   head.weight, head.bias                    a plain head (A x 32, A)
//   head.value.weight, head.value.bias        a dueling head: V (1 x 32, 1) ...
//   head.advantage.weight, head.advantage.bias     ... and the advantages (A x 32, A)
//
// `meta.json` holds a JSON object as uint8 bytes: the shape signature, algo, architecture,
// graph_layer, N, F, A, and per layer its name, kind, widths, bias, activation and (graph
// layer) aggregation, with heads and combine (attention) or reduce, root, normalize (SAGE).
// An example batch with grl's own Q values for it, to check a rebuilt network against:
//
//   example.features (B, N, F) float32, example.adjacency (B, N, N) uint8 (0/1, symmetric,
//   self-loops on present nodes), example.mask (B, N) uint8, example.q (B, N, A) float32
//   (Q of the online network; rows of mask-0 slots are 0).

#include "agents.hpp"
#include "config.hpp"
#include "network_runs.hpp"
#include "network_arrays.hpp"
#include "run.hpp"

#include <grl/io/checkpoint.hpp>
#include <grl/io/npz.hpp>
#include <grl/version.hpp>

#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace grl::train {

/// The whole --export: reads the checkpoint and its run's config.json, writes `npz`.
/// Errors: ConfigError (exit 2) for a missing checkpoint file or the run's config.json;
/// UsageError (2) for a baseline run, which has no network; io::CheckpointError (3) for an
/// unreadable checkpoint or one of another network or agent; std::runtime_error (1) when
/// `npz` cannot be written.
inline void export_npz(const std::filesystem::path& checkpoint, const std::filesystem::path& npz, bool quiet) {
  if (!std::filesystem::is_regular_file(checkpoint))  // as --eval: a missing file is a bad command line
    throw ConfigError("export", "--export '" + checkpoint.string() + "': no such checkpoint file");
  const auto reader = io::CheckpointReader::from_file(checkpoint);
  const std::filesystem::path config_path = checkpoint.parent_path() / "config.json";
  TrainConfig cfg;
  {
    std::ifstream in(config_path);
    if (!in)
      throw ConfigError("", "cannot open '" + config_path.string() + "', the configuration of the run of checkpoint '" +
                                checkpoint.string() + "' (--export reads its algo, architecture and graph_layer)");
    std::stringstream text;
    text << in.rdbuf();
    const json file = parse_config_text(text.str(), "config file '" + config_path.string() + "'");
    cfg = make_config(&file, {}, (checkpoint.parent_path() / "sumo").string());
  }
  const std::string algo(to_string(cfg.algo));
  if (is_baseline(cfg.algo))
    throw UsageError("checkpoint '" + checkpoint.string() + "' is of a run of the baseline '" + algo + "' (" +
                     config_path.string() + "), which has no Q-network to export; expected a run of dqn, "
                     "double_dqn, dueling_dqn or d3qn");
  with_agent_network(cfg, [&](auto net) {
    NetworkRuns<decltype(net)::value>::export_network(cfg, reader, checkpoint, config_path, npz, quiet);
  });
}

template <AgentNetwork Kind>
void NetworkRuns<Kind>::export_network(const TrainConfig& cfg, const io::CheckpointReader& reader,
                                       const std::filesystem::path& checkpoint,
                                       const std::filesystem::path& config_path, const std::filesystem::path& npz,
                                       bool quiet) {
  const std::string algo(to_string(cfg.algo));
  const std::string architecture(architecture_names[static_cast<std::size_t>(cfg.architecture)]);
  with_policy<Environment, Kind>(cfg.algo, cfg.replay, [&]<class Agent>(std::type_identity<Agent>) {
    if constexpr (requires { typename Agent::network_type; }) {
      using Net = typename Agent::network_type;
      Net net(1, 0);
      reader.require_shape(net.shape_signature());
      auto agent = reader.section("agent");
      const std::string rule = agent.get_string("target rule", 64);
      if (rule != Agent::target_rule::name)
        throw io::CheckpointError(reader.what() + ": written by an agent with the " + rule + " target rule; " +
                                  algo + " (" + config_path.string() + ") uses the " + Agent::target_rule::name + " one");
      agent.get<std::uint32_t>("scalar size");
      const auto steps = agent.get<std::int64_t>("steps");
      const auto updates = agent.get<std::int64_t>("updates");
      reader.read_exact("online", net.parameters());

      ordered_json meta;
      meta["format"] = "grl GraphQNetwork weights";
      meta["format_version"] = 1;
      meta["grl_version"] = version_string;
      meta["algo"] = algo;
      meta["architecture"] = architecture;
      meta["graph_layer"] = std::string(to_string(cfg.graph_layer));
      meta["head"] = std::is_same_v<typename Net::head_type, DuelingHead<Net::num_actions>> ? "dueling" : "plain";
      meta["num_nodes"] = Net::num_nodes;
      meta["num_features"] = Net::num_features;
      meta["num_actions"] = Net::num_actions;
      meta["parameter_count"] = Net::parameter_count;
      meta["shape_signature"] = net.shape_signature();
      meta["weight_orientation"] = "weight: Out x In (torch.nn.Linear), bias: Out";
      meta["gcn_normalisation"] =
          "A_hat = D^-1/2 A D^-1/2, A the 0/1 adjacency with its self-loops (nothing added), D its row sums; "
          "rows and columns of degree-0 nodes are 0";
      meta["q_mask"] = "Q rows of slots with mask 0 are 0";
      meta["checkpoint"] = {{"path", checkpoint.string()}, {"steps", steps}, {"updates", updates}};
      io::NpzWriter w;
      add_network_arrays(w, net, meta);
      w.add_text("meta.json", meta.dump(2) + "\n");
      try {
        w.save(npz);
      } catch (const std::exception& e) {
        throw std::runtime_error("cannot write --npz '" + npz.string() + "': " + e.what());
      }
      if (!quiet)
        std::cout << "grl-train: wrote the online network of " << algo << " (" << to_string(cfg.graph_layer) << ", "
                  << architecture << ", " << steps << " steps) from " << checkpoint.string() << " to " << npz.string()
                  << ": " << w.size() << " arrays\n";
    }
  });
}

/// grl-train --export CHECKPOINT --npz FILE [--quiet]: any other option is refused, and an
/// error ends with main.cpp's exit statuses (1 the file cannot be written; 2 a bad command
/// line, a missing checkpoint file, the run's config.json or a baseline run; 3 an unusable
/// checkpoint). Returns the status.
inline int run_export(const CLI::App& app, const std::string& checkpoint, const std::string& npz, bool quiet) {
  for (const CLI::Option* o : app.get_options()) {
    const std::string name = o->get_name();
    if (o->count() > 0 && name != "--export" && name != "--npz" && name != "--quiet") {
      std::cerr << "grl-train: --export takes only --npz and --quiet; " << name << " is not allowed with it\n";
      return 2;
    }
  }
  try {
    export_npz(checkpoint, npz, quiet);
    return 0;
  } catch (const io::CheckpointError& e) {
    std::cerr << "grl-train: " << e.what() << "\n";
    return 3;
  } catch (const ConfigError& e) {
    std::cerr << "grl-train: " << e.what() << "\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "grl-train: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "grl-train: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace grl::train
