#pragma once
// The arrays of grl-train --export for one agent type, compiled in the unit of its entry of the
// network list (run.hpp); the command around it is export_npz.hpp. The .npz holds a NumPy
// archive (grl/io/npz.hpp), which scripts/load_npz_torch.py loads into an equivalent PyTorch
// module.
//
// The checkpoint must hold the agent's network (its shape signature) and its target rule. Arrays, float32, in PyTorch's nn.Linear orientation (weight Out x In,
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
// graph_layer, the scenario with its node features' and actions' names (in column order), N,
// F, A, and per layer its name, kind, widths, bias, activation and (graph
// layer) aggregation, with heads and combine (attention) or reduce, root, normalize (SAGE).
// An example batch with grl's own Q values for it, to check a rebuilt network against:
//
//   example.features (B, N, F) float32, example.adjacency (B, N, N) uint8 (0/1, symmetric,
//   self-loops on present nodes), example.mask (B, N) uint8, example.q (B, N, A) float32
//   (Q of the online network; rows of mask-0 slots are 0).

#include "config.hpp"
#include "network_arrays.hpp"

#include <grl/io/checkpoint.hpp>
#include <grl/io/npz.hpp>
#include <grl/rl/heads.hpp>
#include <grl/version.hpp>

#include <cstdint>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace grl::train {

/// Writes the online network of `Agent` (on scenario `Scenario`) held by `reader` as the .npz `npz`.
template <class Scenario, class Agent>
void export_agent_network(const TrainConfig& cfg, const io::CheckpointReader& reader,
                          const std::filesystem::path& checkpoint, const std::filesystem::path& config_path,
                          const std::filesystem::path& npz, bool quiet) {
  const std::string algo(to_string(cfg.algo));
  const std::string architecture(architecture_name(cfg));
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
  meta["graph_layer"] = std::string(graph_layer_name(cfg));
  meta["head"] = std::is_same_v<typename Net::head_type, DuelingHead<Net::num_actions>> ? "dueling" : "plain";
  meta["scenario"] = std::string(Scenario::name);
  meta["feature_names"] = ordered_json::array();
  for (const auto name : Scenario::feature_names) meta["feature_names"].push_back(std::string(name));
  meta["action_names"] = ordered_json::array();
  for (const auto name : Scenario::action_names) meta["action_names"].push_back(std::string(name));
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
    std::cout << "grl-train: wrote the online network of " << algo << " (" << graph_layer_name(cfg) << ", "
              << architecture << ", " << steps << " steps) from " << checkpoint.string() << " to " << npz.string()
              << ": " << w.size() << " arrays\n";
}

}  // namespace grl::train
