// The arrays of grl-train --export (apps/grl-train/network_arrays.hpp) without SUMO: the
// layers read from shape signatures of the reference network and of other compositions (a
// biased graph conv, several graph FC and policy layers, identity activations, the CSR and
// self-loop aggregations, graph attention and GraphSAGE), signatures refused with the element named, the example batch in
// grl's graph convention, and the weights in PyTorch's orientation. The round trip through
// NumPy and PyTorch is tests/train/test_npz_export.py.

#include "network_arrays.hpp"

#include <grl/rl/heads.hpp>
#include <grl/rl/q_network.hpp>

#include <doctest/doctest.h>

#include <cstring>
#include <initializer_list>
#include <string>
#include <vector>

using namespace grl;
using grl::train::network_layers;

namespace {

struct Other : ReferenceArchitecture {
  using encoder = Layers<Dense<16>>;
  using graph_conv = GraphConv<8, ReLU, WithBias, SparseAggregation>;
  using graph_fc = Layers<Dense<8>, Dense<12, Identity>>;
  using policy = Layers<Dense<10>, Dense<10>, Dense<6>>;
};

std::string refusal(const std::string& signature) {
  try {
    network_layers(signature);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

/// The float values of array `name` (its .npy bytes after the 128-byte header) in `zip`.
std::vector<float> array_values(const std::vector<std::byte>& zip, const std::string& name, std::size_t count) {
  const std::string all(reinterpret_cast<const char*>(zip.data()), zip.size());
  const auto at = all.find(name + ".npy\x93NUMPY");  // the local header's name, then the data
  REQUIRE_MESSAGE(at != std::string::npos, name);
  const std::size_t header = at + name.size() + 4;
  const auto hlen = static_cast<unsigned char>(all[header + 8]) + 256u * static_cast<unsigned char>(all[header + 9]);
  std::vector<float> v(count);
  std::memcpy(v.data(), all.data() + header + 10 + hlen, count * sizeof(float));
  return v;
}

void check_has(const io::NpzWriter& w, std::initializer_list<const char*> names) {
  for (const char* name : names) CHECK_MESSAGE(w.has(name), name);
}

}  // namespace

TEST_CASE("the reference network's layers, named by block, in parameter order") {
  const GraphQNetwork<40, 8, 3, float, DuelingHead<3>> net(1, 7);
  const auto layers = network_layers(net.shape_signature());
  std::vector<std::string> names;
  for (const auto& l : layers) names.push_back(l.name);
  CHECK(names == std::vector<std::string>{"encoder.0", "encoder.1", "graph_conv", "graph_fc.0", "policy.0",
                                          "policy.1", "head"});
  CHECK(layers[0].in == 8);
  CHECK(layers[2].kind == "graph_conv");
  CHECK_FALSE(layers[2].bias);
  CHECK(layers[2].aggregation == "dense");
  CHECK(layers[4].in == 64);  // [graph block, encoder]
  CHECK(layers[6].kind == "dueling_head");
  CHECK(layers[6].out == 3);
  CHECK(layers[6].columns() == 4);
  CHECK(layers[6].offset + layers[6].parameter_count() == net.parameter_count);
  CHECK(layers[1].offset == 8 * 32 + 32);
}

TEST_CASE("another composition: biased CSR graph conv, two graph FC layers, three policy layers") {
  const GraphQNetwork<6, 4, 2, float, PlainHead<2>, Other> net(1, 3);
  const auto layers = network_layers(net.shape_signature());
  REQUIRE(layers.size() == 8);
  CHECK(layers[1].name == "graph_conv");
  CHECK(layers[1].bias);
  CHECK(layers[1].aggregation == "csr");
  CHECK(layers[3].name == "graph_fc.1");
  CHECK(layers[3].activation == "identity");
  CHECK(layers[4].name == "policy.0");
  CHECK(layers[4].in == 12 + 16);
  CHECK(layers[6].name == "policy.2");
  CHECK(layers[7].name == "head");
  CHECK(layers[7].kind == "dense");
  CHECK(layers[7].activation == "identity");
  CHECK(layers[7].offset + layers[7].parameter_count() == net.parameter_count);

  const GraphQNetwork<6, 4, 3, float, PlainHead<3>, SelfLoopArchitecture> blind(1, 3);
  CHECK(network_layers(blind.shape_signature())[2].aggregation == "self_loops");
}

TEST_CASE("graph attention and GraphSAGE in the graph layer's slot: their options and parameter counts") {
  const GraphQNetwork<40, 8, 3, float, DuelingHead<3>, GatArchitecture> gat(1, 5);
  const auto g = network_layers(gat.shape_signature());
  REQUIRE(g.size() == 7);
  CHECK(g[2].name == "graph_conv");
  CHECK(g[2].kind == "graph_attention");
  CHECK(g[2].heads == 4);
  CHECK(g[2].combine == "mean");
  CHECK(g[2].columns() == 4 * 32);  // four full-width heads, averaged
  CHECK(g[2].bias);
  CHECK(g[2].aggregation == "dense");
  CHECK(g[2].parameter_count() == 32 * 128 + 2 * 128 + 32);
  CHECK(g.back().offset + g.back().parameter_count() == gat.parameter_count);

  const GraphQNetwork<40, 8, 3, float, PlainHead<3>, SageArchitecture> sage(1, 5);
  const auto s = network_layers(sage.shape_signature());
  REQUIRE(s.size() == 7);
  CHECK(s[2].kind == "graph_sage");
  CHECK(s[2].reduce == "mean");
  CHECK(s[2].root);
  CHECK_FALSE(s[2].normalize);
  CHECK(s[2].parameter_count() == 2 * 32 * 32 + 32);
  CHECK(s.back().offset + s.back().parameter_count() == sage.parameter_count);

  struct Concat4 : ReferenceArchitecture {
    using graph_conv = GraphAttention<8, 4, Identity, Concat, NoBias, SparseAggregation>;
  };
  const GraphQNetwork<6, 4, 2, float, PlainHead<2>, Concat4> concat(1, 3);
  const auto c = network_layers(concat.shape_signature());
  CHECK(c[2].combine == "concat");
  CHECK(c[2].columns() == 8);
  CHECK(c[2].aggregation == "csr");
  CHECK(c.back().offset + c.back().parameter_count() == concat.parameter_count);
  struct SumNoRoot : ReferenceArchitecture {
    using graph_conv = GraphSage<16, Sum, ReLU, NoBias, DenseAggregation, NoRootWeight, L2Normalize>;
  };
  const GraphQNetwork<6, 4, 2, float, PlainHead<2>, SumNoRoot> sum(1, 3);
  const auto n = network_layers(sum.shape_signature());
  CHECK(n[2].reduce == "sum");
  CHECK_FALSE(n[2].root);
  CHECK(n[2].normalize);
  CHECK(n.back().offset + n.back().parameter_count() == sum.parameter_count);
}

TEST_CASE("the attention and SAGE arrays under PyG's names, in PyTorch's orientation") {
  const GraphQNetwork<6, 4, 3, float, PlainHead<3>, GatArchitecture> gat(1, 9);
  io::NpzWriter w;
  nlohmann::ordered_json meta;
  train::add_network_arrays(w, gat, meta);
  check_has(w, {"graph_conv.lin.weight", "graph_conv.att_src", "graph_conv.att_dst", "graph_conv.bias"});
  CHECK_FALSE(w.has("graph_conv.weight"));
  CHECK(meta["layers"][2]["heads"] == 4);
  CHECK(meta["layers"][2]["combine"] == "mean");
  const auto zip = w.serialise();
  const auto p = gat.parameters();
  const std::size_t o = network_layers(gat.shape_signature())[2].offset;
  const auto lin = array_values(zip, "graph_conv.lin.weight", 128 * 32);  // W is 32 x 128 in grl
  for (int c = 0; c < 128; c += 17)
    for (int i = 0; i < 32; ++i) CHECK(lin[c * 32 + i] == p[o + i * 128 + c]);
  const auto src = array_values(zip, "graph_conv.att_src", 128);
  const auto dst = array_values(zip, "graph_conv.att_dst", 128);
  CHECK(src[0] == p[o + 32 * 128]);
  CHECK(dst[127] == p[o + 32 * 128 + 2 * 128 - 1]);

  const GraphQNetwork<6, 4, 3, float, PlainHead<3>, SageArchitecture> sage(1, 9);
  io::NpzWriter ws;
  nlohmann::ordered_json ms;
  train::add_network_arrays(ws, sage, ms);
  check_has(ws, {"graph_conv.lin_l.weight", "graph_conv.lin_l.bias", "graph_conv.lin_r.weight"});
  CHECK_FALSE(ws.has("graph_conv.lin_r.bias"));
  const auto zs = ws.serialise();
  const auto q = sage.parameters();
  const std::size_t so = network_layers(sage.shape_signature())[2].offset;
  const auto root = array_values(zs, "graph_conv.lin_r.weight", 32 * 32);
  for (int c = 0; c < 32; c += 5)
    for (int i = 0; i < 32; ++i) CHECK(root[c * 32 + i] == q[so + 32 * 32 + i * 32 + c]);
  CHECK(array_values(zs, "graph_conv.lin_l.bias", 1)[0] == q[so + 2 * 32 * 32]);
}

TEST_CASE("signatures without a PyTorch counterpart or out of order are refused, naming the element") {
  const std::string ok = "GraphQNetwork<N=4,F=2,A=3>[Dense 2x4 bias relu|GraphConv 4x4 nobias relu dense|"
                         "Dense 4x4 bias relu|Concat 8|Dense 8x4 bias relu|Dense 4x3 bias identity]";
  CHECK(network_layers(ok).size() == 5);
  // The network of `ok` with `element` as its graph layer.
  auto graph_refusal = [](const std::string& element) {
    return refusal("GraphQNetwork<N=4,F=2,A=3>[Dense 2x4 bias relu|" + element +
                   "|Dense 4x4 bias relu|Concat 8|Dense 8x4 bias relu|Dense 4x3 bias identity]");
  };
  CHECK(graph_refusal("GraphAttention 4x4 heads=2").find("element 'GraphAttention 4x4 heads=2'") != std::string::npos);
  CHECK(graph_refusal("GraphGin 4x4 bias relu dense").find("only Dense, GraphConv, GraphAttention, GraphSage") !=
        std::string::npos);
  CHECK(graph_refusal("GraphSage 4x4 mean root nonorm bias relu self_loops").find("aggregation 'self_loops'") !=
        std::string::npos);
  CHECK(graph_refusal("GraphAttention 4x6 heads 4 concat bias relu dense").find("multiple of the heads") !=
        std::string::npos);
  CHECK(refusal("GraphQNetwork<N=4,F=2,A=3>[Dense 2x4 bias tanh|GraphConv 4x4 nobias relu dense|Dense 4x4 bias "
                "relu|Concat 8|Dense 8x4 bias relu|Dense 4x3 bias identity]")
            .find("activation 'tanh'") != std::string::npos);
  CHECK(refusal("GraphQNetwork<N=4,F=2,A=3>[Dense 2x4 bias relu|GraphConv 4x4 nobias relu dense|Dense 4x4 bias "
                "relu|Concat 9|Dense 9x4 bias relu|Dense 4x3 bias identity]")
            .find("element 'Concat 9'") != std::string::npos);
  CHECK(refusal("GraphQNetwork<N=4,F=2,A=3>[Dense 2x4 bias relu|GraphConv 5x4 nobias relu dense|Dense 4x4 bias "
                "relu|Concat 8|Dense 8x4 bias relu|Dense 4x3 bias identity]")
            .find("input width 5, expected 4") != std::string::npos);
  CHECK(refusal("GraphQNetwork<N=4,F=2,A=3>[Dense 2x4 bias relu|Dense 4x3 bias identity]")
            .find("expected the head after the policy layers") != std::string::npos);
  CHECK(refusal("rule_based").find("expected GraphQNetwork<") != std::string::npos);
}

TEST_CASE("the example batch follows grl's graph convention") {
  using Obs = GraphObservation<40, 8, float>;
  const auto examples = train::example_observations<Obs>();
  REQUIRE(examples.size() == 4);
  int edges = 0, agents = 0;
  for (const auto& s : examples) {
    CHECK(s.adjacency == s.adjacency.transpose());
    for (int n = 0; n < 40; ++n) {
      const bool present = s.adjacency(n, n) == 1;
      CHECK(present == (s.features.row(n).array() != 0).any());
      CHECK(present == (s.adjacency.row(n).array() != 0).any());
      if (s.mask(n)) CHECK(present);
      agents += s.mask(n);
    }
    edges += static_cast<int>((s.adjacency.cast<int>().array() != 0).count()) - static_cast<int>(s.adjacency.diagonal().cast<int>().sum());
  }
  CHECK(edges > 0);
  CHECK(agents > 0);
  CHECK(examples[3].mask.cast<int>().sum() == 1);
  CHECK(examples[3].adjacency.cast<int>().sum() == 1);
  CHECK(examples[2].adjacency.cast<int>().sum() == 40 * 40);
}

TEST_CASE("weights in PyTorch's orientation, the dueling head split into its two streams") {
  const GraphQNetwork<6, 4, 3, float, DuelingHead<3>, Other> net(1, 11);
  io::NpzWriter w;
  nlohmann::ordered_json meta;
  train::add_network_arrays(w, net, meta);
  CHECK(meta["layers"].size() == 8);
  CHECK(meta["example_graphs"] == 4);
  check_has(w, {"encoder.0.weight", "encoder.0.bias", "graph_conv.weight", "graph_conv.bias", "graph_fc.1.weight",
               "policy.2.bias", "head.value.weight", "head.value.bias", "head.advantage.weight",
               "head.advantage.bias", "example.features", "example.adjacency", "example.mask", "example.q"});
  CHECK_FALSE(w.has("head.weight"));
  const auto zip = w.serialise();
  const auto layers = network_layers(net.shape_signature());
  const auto p = net.parameters();
  // encoder.0: W is 4 x 16 row-major in grl; the array is 16 x 4.
  const auto enc = array_values(zip, "encoder.0.weight", 16 * 4);
  for (int o = 0; o < 16; ++o)
    for (int i = 0; i < 4; ++i) CHECK(enc[o * 4 + i] == p[i * 16 + o]);
  // The head: W is 6 x (1 + 3), column 0 the value stream; then b (4).
  const std::size_t h = layers.back().offset;
  const auto value = array_values(zip, "head.value.weight", 6);
  const auto adv = array_values(zip, "head.advantage.weight", 3 * 6);
  for (int i = 0; i < 6; ++i) {
    CHECK(value[i] == p[h + i * 4]);
    for (int a = 0; a < 3; ++a) CHECK(adv[a * 6 + i] == p[h + i * 4 + 1 + a]);
  }
  CHECK(array_values(zip, "head.value.bias", 1)[0] == p[h + 24]);
  CHECK(array_values(zip, "head.advantage.bias", 3) == std::vector<float>{p[h + 25], p[h + 26], p[h + 27]});
}
