#pragma once
// A GraphQNetwork's parameters as named arrays for grl-train --export (export_npz.hpp; the
// names and the metadata are listed there): the layers read from the shape signature, the
// weights transposed to PyTorch's Out x In, and an example batch with the network's Q.
// Free of libsumo, so its tests need only the core headers.

#include <grl/graph/observation.hpp>
#include <grl/io/npz.hpp>
#include <grl/nn/random.hpp>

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
  std::string kind;         ///< "dense", "graph_conv" or "dueling_head"
  int in = 0;               ///< input width
  int out = 0;              ///< output width (dueling_head: A; its W has 1 + A columns)
  bool bias = true;
  std::string activation;   ///< "relu" or "identity"
  std::string aggregation;  ///< graph_conv only: "dense", "csr" or "self_loops"
  std::size_t offset = 0;   ///< its first parameter in the flat vector

  /// Columns of W in grl's layout (In x columns, row-major), also the length of b.
  int columns() const { return kind == "dueling_head" ? 1 + out : out; }
  std::size_t parameter_count() const {
    return static_cast<std::size_t>(in) * columns() + (bias ? static_cast<std::size_t>(columns()) : 0);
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
/// in parameter order, named by block: the layers before the GraphConv are the encoder,
/// those between it and the Concat the graph FC, those after it the policy, the last one the
/// head. Throws std::invalid_argument for a layer PyTorch's side has no counterpart for
/// (anything but Dense, GraphConv and DuelingHead) or widths that do not chain.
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
    } else if (kind == "Dense" || kind == "GraphConv") {
      const bool conv = kind == "GraphConv";
      if (tokens.size() != (conv ? 5u : 4u))
        throw fail(element, conv ? "expected 'GraphConv InxOut bias|nobias ACTIVATION AGGREGATION'"
                                 : "expected 'Dense InxOut bias|nobias ACTIVATION'");
      std::tie(l.in, l.out) = detail::parse_widths(tokens[1], element, false);
      if (tokens[2] != "bias" && tokens[2] != "nobias") throw fail(element, "expected bias or nobias");
      l.bias = tokens[2] == "bias";
      l.activation = tokens[3];
      if (l.activation != "relu" && l.activation != "identity")
        throw fail(element, "activation '" + l.activation + "': expected relu or identity");
      l.kind = conv ? "graph_conv" : "dense";
      if (conv) {
        l.aggregation = tokens[4];
        if (l.aggregation != "dense" && l.aggregation != "csr" && l.aggregation != "self_loops")
          throw fail(element, "aggregation '" + l.aggregation + "': expected dense, csr or self_loops");
      }
    } else {
      throw fail(element, "only Dense, GraphConv and DuelingHead layers can be exported");
    }
    if (next_in != -1 && l.in != next_in)
      throw fail(element, "input width " + std::to_string(l.in) + ", expected " + std::to_string(next_in));
    if (l.kind == "graph_conv") {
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
    const float* W = p.data() + l.offset;  // In x cols, row-major
    const float* b = l.bias ? W + static_cast<std::size_t>(l.in) * cols : nullptr;
    // Columns [c0, c1) of W as a (c1 - c0) x In matrix: PyTorch's orientation.
    auto add_linear = [&](const std::string& name, int c0, int c1) {
      std::vector<float> wt;
      wt.reserve(static_cast<std::size_t>(c1 - c0) * l.in);
      for (int c = c0; c < c1; ++c)
        for (int i = 0; i < l.in; ++i) wt.push_back(W[static_cast<std::size_t>(i) * cols + c]);
      w.add(name + ".weight", wt, {static_cast<std::size_t>(c1 - c0), static_cast<std::size_t>(l.in)});
      if (b) w.add(name + ".bias", std::span<const float>(b + c0, static_cast<std::size_t>(c1 - c0)));
    };
    if (l.kind == "dueling_head") {
      add_linear(l.name + ".value", 0, 1);
      add_linear(l.name + ".advantage", 1, cols);
    } else {
      add_linear(l.name, 0, cols);
    }
    nlohmann::ordered_json j;
    j["name"] = l.name;
    j["kind"] = l.kind;
    j["in"] = l.in;
    j["out"] = l.out;
    j["bias"] = l.bias;
    j["activation"] = l.activation;
    if (!l.aggregation.empty()) j["aggregation"] = l.aggregation;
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
