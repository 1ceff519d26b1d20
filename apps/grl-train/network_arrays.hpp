#pragma once
// A GraphQNetwork's parameters as named arrays for grl-train --export (export_npz.hpp; the
// names and the metadata are listed there): the layers read from the shape signature, the
// weights transposed to PyTorch's Out x In, and an example batch with the network's Q.
// Free of libsumo, so its tests need only the core headers.

#include <grl/graph/observation.hpp>
#include <grl/io/npz.hpp>
#include <grl/core/rng.hpp>

#include <nlohmann/json.hpp>

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace grl::train {

/// One layer with parameters, read from a GraphQNetwork shape signature.
struct NetworkLayer {
  std::string name;         ///< array name prefix: "encoder.0", "graph_conv", "head"
  std::string kind;         ///< "dense", "graph_conv", "graph_attention", "graph_sage" or "dueling_head"
  int in = 0;               ///< input width
  int out = 0;              ///< output width (dueling_head: A; its W has 1 + A columns)
  bool bias = true;
  std::string activation;   ///< "relu" or "identity"
  std::string aggregation;  ///< graph layers only: "dense", "csr" or (graph_conv) "self_loops"
  int heads = 0;            ///< graph_attention only: attention heads
  std::string combine;      ///< graph_attention only: "concat" or "mean" of the heads
  std::string reduce;       ///< graph_sage only: "mean" or "sum" over the neighbours
  bool root = false;        ///< graph_sage only: a root weight for the node itself
  bool normalize = false;   ///< graph_sage only: L2-normalised output
  std::size_t offset = 0;   ///< its first parameter in the flat vector

  /// The graph block's layer: the one between the encoder and the graph FC.
  bool graph() const { return kind == "graph_conv" || kind == "graph_attention" || kind == "graph_sage"; }
  /// Columns of W in grl's layout (In x columns, row-major): Out, 1 + A for the dueling head,
  /// Heads * C for attention (C = Out / Heads under concat, Out under mean).
  int columns() const {
    if (kind == "dueling_head") return 1 + out;
    if (kind == "graph_attention") return combine == "concat" ? out : heads * out;
    return out;
  }
  std::size_t parameter_count() const {
    const std::size_t w = static_cast<std::size_t>(in) * columns();
    const std::size_t b = bias ? static_cast<std::size_t>(kind == "dueling_head" ? columns() : out) : 0;
    if (kind == "graph_attention") return w + 2 * static_cast<std::size_t>(columns()) + b;  // + a_src, a_dst
    if (kind == "graph_sage") return (root ? 2 : 1) * w + b;                               // + W_root
    return w + b;
  }
};

namespace detail {

inline std::vector<std::string> split_on(std::string_view s, char sep) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  for (;;) {
    const auto end = s.find(sep, begin);
    out.emplace_back(s.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin));
    if (end == std::string_view::npos) return out;
    begin = end + 1;
  }
}

inline int parse_width(std::string_view text, std::string_view element) {
  int v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc{} || r.ptr != text.data() + text.size() || v < 1)
    throw std::invalid_argument("shape signature element '" + std::string(element) + "': width '" +
                                std::string(text) + "' is not a positive integer");
  return v;
}

/// "8x32" -> {8, 32}; "32x(1+3)" -> {32, 3} when `dueling`.
inline std::pair<int, int> parse_widths(std::string_view text, std::string_view element, bool dueling) {
  const auto x = text.find('x');
  if (x == std::string_view::npos)
    throw std::invalid_argument("shape signature element '" + std::string(element) + "': expected widths InxOut");
  std::string_view out = text.substr(x + 1);
  if (dueling) {
    if (out.size() < 5 || out.substr(0, 3) != "(1+" || out.back() != ')')
      throw std::invalid_argument("shape signature element '" + std::string(element) +
                                  "': expected widths Inx(1+A)");
    out = out.substr(3, out.size() - 4);
  }
  return {parse_width(text.substr(0, x), element), parse_width(out, element)};
}

}  // namespace detail

/// The layers of a GraphQNetwork shape signature ("GraphQNetwork<N=40,F=8,A=3>[Dense 8x32
/// bias relu|...|GraphConv 32x32 nobias relu dense|...|Concat 64|...|DuelingHead 32x(1+3)]")
/// in parameter order, named by block: the layers before the graph layer (GraphConv,
/// GraphAttention or GraphSage) are the encoder, those between it and the Concat the graph
/// FC, those after it the policy, the last one the head. Throws std::invalid_argument for a
/// layer PyTorch's side has no counterpart for (anything but Dense, the three graph layers and
/// DuelingHead) or widths that do not chain.
inline std::vector<NetworkLayer> network_layers(std::string_view signature) {
  const auto open = signature.find('[');
  const auto close = signature.rfind(']');
  if (open == std::string_view::npos || close == std::string_view::npos || close < open ||
      signature.substr(0, open).find("GraphQNetwork<") != 0)
    throw std::invalid_argument("shape signature '" + std::string(signature) +
                                "': expected GraphQNetwork<N=..,F=..,A=..>[layers]");
  const auto elements = detail::split_on(signature.substr(open + 1, close - open - 1), '|');
  std::vector<NetworkLayer> layers;
  enum { encoder, graph_fc, policy } block = encoder;
  int block_index = 0;   // layers of the current block so far
  int next_in = -1;      // the input width the next layer must have (-1: the first, any)
  int encoder_width = 0;
  bool seen_graph_conv = false;
  auto fail = [&](const std::string& element, const std::string& why) {
    return std::invalid_argument("shape signature element '" + element + "' of '" + std::string(signature) +
                                 "': " + why);
  };
  // "bias|nobias ACTIVATION [AGGREGATION]" from tokens[at] on: the tail the layer kinds share.
  auto read_tail = [&](NetworkLayer& l, const std::vector<std::string>& tokens, std::size_t at,
                       const std::string& element) {
    if (tokens[at] != "bias" && tokens[at] != "nobias") throw fail(element, "expected bias or nobias");
    l.bias = tokens[at] == "bias";
    l.activation = tokens[at + 1];
    if (l.activation != "relu" && l.activation != "identity")
      throw fail(element, "activation '" + l.activation + "': expected relu or identity");
    if (!l.graph()) return;
    l.aggregation = tokens[at + 2];
    const bool self_loops = l.kind == "graph_conv";  // the GCN's ablation only
    if (l.aggregation != "dense" && l.aggregation != "csr" && (!self_loops || l.aggregation != "self_loops"))
      throw fail(element, "aggregation '" + l.aggregation + "': expected dense, csr" +
                              (self_loops ? " or self_loops" : " (self_loops is GraphConv's only)"));
  };
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const std::string& element = elements[i];
    const auto tokens = detail::split_on(element, ' ');
    const std::string& kind = tokens[0];
    const bool last = i + 1 == elements.size();
    if (kind == "Concat") {
      if (tokens.size() != 2 || block != graph_fc || block_index == 0)
        throw fail(element, "expected 'Concat W' after the graph conv and its FC layers");
      const int width = detail::parse_width(tokens[1], element);
      if (width != next_in + encoder_width)
        throw fail(element, "expected the graph FC's width plus the encoder's, " + std::to_string(next_in) +
                                " + " + std::to_string(encoder_width));
      next_in = width;
      block = policy;
      block_index = 0;
      continue;
    }
    NetworkLayer l;
    if (kind == "DuelingHead") {
      if (!last || tokens.size() != 2) throw fail(element, "expected 'DuelingHead Inx(1+A)' as the last layer");
      std::tie(l.in, l.out) = detail::parse_widths(tokens[1], element, true);
      l.kind = "dueling_head";
      l.activation = "identity";
    } else if (kind == "GraphAttention") {  // GraphAttention InxOut heads H concat|mean BIAS ACT AGG
      if (tokens.size() != 8 || tokens[2] != "heads")
        throw fail(element, "expected 'GraphAttention InxOut heads H concat|mean bias|nobias ACTIVATION AGGREGATION'");
      std::tie(l.in, l.out) = detail::parse_widths(tokens[1], element, false);
      l.kind = "graph_attention";
      l.heads = detail::parse_width(tokens[3], element);
      l.combine = tokens[4];
      if (l.combine != "concat" && l.combine != "mean") throw fail(element, "expected concat or mean heads");
      if (l.combine == "concat" && l.out % l.heads != 0)
        throw fail(element, "under concat the output width must be a multiple of the heads");
      read_tail(l, tokens, 5, element);
    } else if (kind == "GraphSage") {  // GraphSage InxOut mean|sum root|noroot l2norm|nonorm BIAS ACT AGG
      if (tokens.size() != 8)
        throw fail(element, "expected 'GraphSage InxOut mean|sum root|noroot l2norm|nonorm bias|nobias "
                            "ACTIVATION AGGREGATION'");
      std::tie(l.in, l.out) = detail::parse_widths(tokens[1], element, false);
      l.kind = "graph_sage";
      l.reduce = tokens[2];
      if (l.reduce != "mean" && l.reduce != "sum") throw fail(element, "expected mean or sum");
      if (tokens[3] != "root" && tokens[3] != "noroot") throw fail(element, "expected root or noroot");
      if (tokens[4] != "l2norm" && tokens[4] != "nonorm") throw fail(element, "expected l2norm or nonorm");
      l.root = tokens[3] == "root";
      l.normalize = tokens[4] == "l2norm";
      read_tail(l, tokens, 5, element);
    } else if (kind == "Dense" || kind == "GraphConv") {
      const bool conv = kind == "GraphConv";
      if (tokens.size() != (conv ? 5u : 4u))
        throw fail(element, conv ? "expected 'GraphConv InxOut bias|nobias ACTIVATION AGGREGATION'"
                                 : "expected 'Dense InxOut bias|nobias ACTIVATION'");
      std::tie(l.in, l.out) = detail::parse_widths(tokens[1], element, false);
      l.kind = conv ? "graph_conv" : "dense";
      read_tail(l, tokens, 2, element);
    } else {
      throw fail(element, "only Dense, GraphConv, GraphAttention, GraphSage and DuelingHead layers can be exported");
    }
    if (next_in != -1 && l.in != next_in)
      throw fail(element, "input width " + std::to_string(l.in) + ", expected " + std::to_string(next_in));
    if (l.graph()) {
      if (seen_graph_conv || block != encoder || layers.empty())
        throw fail(element, "expected exactly one graph conv, after the encoder");
      seen_graph_conv = true;
      encoder_width = layers.back().out;
      l.name = "graph_conv";
      block = graph_fc;
      block_index = 0;
    } else if (last) {
      if (block != policy || block_index == 0) throw fail(element, "expected the head after the policy layers");
      l.name = "head";
    } else {
      l.name = std::string(block == encoder ? "encoder." : block == graph_fc ? "graph_fc." : "policy.") +
               std::to_string(block_index++);
    }
    next_in = l.out;
    l.offset = layers.empty() ? 0 : layers.back().offset + layers.back().parameter_count();
    layers.push_back(std::move(l));
  }
  if (!seen_graph_conv || block != policy || layers.back().name != "head")
    throw std::invalid_argument("shape signature '" + std::string(signature) +
                                "': expected encoder, graph conv, graph FC, Concat, policy and head");
  return layers;
}

/// A synthetic batch in grl's graph convention (empty slots: zero row, no edges, mask 0;
/// present nodes: a self-loop, symmetric edges; agents in the upper half of the slots),
/// from sparse to complete, with one graph of a single agent and no other vehicle.
template <class Obs>
std::vector<Obs> example_observations() {
  constexpr int N = Obs::num_nodes, F = Obs::num_features;
  struct Density {
    double present, edge;
  };
  const Density densities[] = {{0.75, 0.25}, {0.4, 0.1}, {1.0, 1.0}, {0.0, 0.0}};
  Rng rng(0x6e707a5f6578616dULL);
  std::vector<Obs> out;
  for (const auto& d : densities) {
    Obs s;
    for (int n = 0; n < N; ++n) {
      const bool present = rng.uniform01() < d.present || (d.present == 0.0 && n == N / 2);
      if (!present) continue;
      for (int f = 0; f < F; ++f) s.features(n, f) = static_cast<typename Obs::scalar_type>(rng.uniform01());
      s.adjacency(n, n) = 1;
      s.mask(n) = n >= N / 2 ? 1 : 0;
    }
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < i; ++j)
        if (s.adjacency(i, i) && s.adjacency(j, j) && rng.uniform01() < d.edge) s.adjacency(i, j) = s.adjacency(j, i) = 1;
    out.push_back(s);
  }
  return out;
}

/// Adds `net`'s parameters as the arrays named above, its layers to meta["layers"], and the
/// example batch with the network's Q values.
template <class Net>
void add_network_arrays(io::NpzWriter& w, const Net& net, nlohmann::ordered_json& meta) {
  static_assert(std::is_same_v<typename Net::scalar_type, float>, "the arrays are float32 ('<f4')");
  constexpr int N = Net::num_nodes, F = Net::num_features, A = Net::num_actions;
  const auto layers = network_layers(net.shape_signature());
  const std::span<const float> p = net.parameters();
  const NetworkLayer& head = layers.back();
  const std::size_t counted = head.offset + head.parameter_count();
  if (counted != p.size() || head.out != A || layers.front().in != F)
    throw std::logic_error("add_network_arrays: the layers of '" + net.shape_signature() + "' take " +
                           std::to_string(layers.front().in) + " features to " + std::to_string(head.out) +
                           " actions with " + std::to_string(counted) + " parameters; the network has " +
                           std::to_string(F) + ", " + std::to_string(A) + " and " + std::to_string(p.size()));
  meta["layers"] = nlohmann::ordered_json::array();
  for (const auto& l : layers) {
    const int cols = l.columns();
    const std::size_t w_count = static_cast<std::size_t>(l.in) * cols;
    const float* W = p.data() + l.offset;  // In x cols, row-major
    // Columns [c0, c1) of the In x cols matrix at `m` as a (c1 - c0) x In array: PyTorch's orientation.
    auto add_weight = [&](const std::string& name, const float* m, int c0, int c1) {
      std::vector<float> wt;
      wt.reserve(static_cast<std::size_t>(c1 - c0) * l.in);
      for (int c = c0; c < c1; ++c)
        for (int i = 0; i < l.in; ++i) wt.push_back(m[static_cast<std::size_t>(i) * cols + c]);
      w.add(name + ".weight", wt, {static_cast<std::size_t>(c1 - c0), static_cast<std::size_t>(l.in)});
    };
    auto add_bias = [&](const std::string& name, const float* b, int c0, int c1) {
      if (l.bias) w.add(name + ".bias", std::span<const float>(b + c0, static_cast<std::size_t>(c1 - c0)));
    };
    if (l.kind == "dueling_head") {
      add_weight(l.name + ".value", W, 0, 1);
      add_bias(l.name + ".value", W + w_count, 0, 1);
      add_weight(l.name + ".advantage", W, 1, cols);
      add_bias(l.name + ".advantage", W + w_count, 1, cols);
    } else if (l.kind == "graph_attention") {
      // PyG GATConv's state_dict: lin.weight (H*C x In), att_src and att_dst (1, H, C), bias.
      const std::size_t heads = static_cast<std::size_t>(l.heads), c = static_cast<std::size_t>(cols) / heads;
      add_weight(l.name + ".lin", W, 0, cols);
      w.add(l.name + ".att_src", std::span<const float>(W + w_count, heads * c), {1, heads, c});
      w.add(l.name + ".att_dst", std::span<const float>(W + w_count + heads * c, heads * c), {1, heads, c});
      add_bias(l.name, W + w_count + 2 * heads * c, 0, l.out);
    } else if (l.kind == "graph_sage") {
      // PyG SAGEConv's state_dict: lin_l (the neighbours, with the bias), lin_r (the root, none).
      add_weight(l.name + ".lin_l", W, 0, cols);
      if (l.root) add_weight(l.name + ".lin_r", W + w_count, 0, cols);
      add_bias(l.name + ".lin_l", W + (l.root ? 2 : 1) * w_count, 0, l.out);
    } else {
      add_weight(l.name, W, 0, cols);
      add_bias(l.name, W + w_count, 0, cols);
    }
    nlohmann::ordered_json j;
    j["name"] = l.name;
    j["kind"] = l.kind;
    j["in"] = l.in;
    j["out"] = l.out;
    j["bias"] = l.bias;
    j["activation"] = l.activation;
    if (!l.aggregation.empty()) j["aggregation"] = l.aggregation;
    if (l.kind == "graph_attention") {
      j["heads"] = l.heads;
      j["combine"] = l.combine;
    }
    if (l.kind == "graph_sage") {
      j["reduce"] = l.reduce;
      j["root"] = l.root;
      j["normalize"] = l.normalize;
    }
    meta["layers"].push_back(j);
  }

  using Obs = GraphObservation<N, F, float>;
  const auto examples = example_observations<Obs>();
  const int B = static_cast<int>(examples.size());
  typename Net::inference_type q_net(net, B);
  auto batch = Net::inference_type::make_batch(B);
  for (int g = 0; g < B; ++g) batch.set_graph(g, examples[static_cast<std::size_t>(g)]);
  const auto& q = q_net.forward(batch);
  std::vector<float> features, qs;
  std::vector<std::uint8_t> adjacency, mask;
  for (const auto& s : examples) {
    for (int n = 0; n < N; ++n) {
      for (int f = 0; f < F; ++f) features.push_back(s.features(n, f));
      for (int m = 0; m < N; ++m) adjacency.push_back(s.adjacency(n, m));
      mask.push_back(s.mask(n));
    }
  }
  for (int r = 0; r < B * N; ++r)
    for (int a = 0; a < A; ++a) qs.push_back(q(r, a));
  const auto b = static_cast<std::size_t>(B);
  w.add("example.features", features, {b, N, F});
  w.add("example.adjacency", adjacency, {b, N, N});
  w.add("example.mask", mask, {b, N});
  w.add("example.q", qs, {b, N, A});
  meta["example_graphs"] = B;
}

}  // namespace grl::train
