// The arrays of grl-train --export (apps/grl-train/network_arrays.hpp) without SUMO: the
// arrays and meta.json's layers of the reference network and of other compositions (a biased
// graph conv, several graph FC and policy layers, identity activations, the CSR and self-loop
// aggregations, graph attention and GraphSAGE), the example batch in grl's graph convention,
// the weights in PyTorch's orientation, and a checkpoint written by an earlier grl-train
// exported to the very arrays that grl-train wrote for it. The round trip through NumPy and
// PyTorch is tests/train/test_npz_export.py.

#include "network_arrays.hpp"
#include "../qnet/test_architectures.hpp"

#include <grl/rl/agent_checkpoint.hpp>
#include <grl/rl/agents.hpp>
#include <grl/rl/heads.hpp>
#include <grl/rl/q_network.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <string>
#include <vector>

using namespace grl;

namespace {

using Other = grl_test::OtherArchitecture;

/// The entries of a ZIP archive of stored entries (what NpzWriter and numpy.savez write):
/// name -> bytes, read from the local file headers.
std::map<std::string, std::vector<std::byte>> zip_entries(const std::vector<std::byte>& zip) {
  auto u16 = [&](std::size_t at) {
    return static_cast<std::size_t>(zip.at(at)) | static_cast<std::size_t>(zip.at(at + 1)) << 8;
  };
  auto u32 = [&](std::size_t at) { return u16(at) | u16(at + 2) << 16; };
  std::map<std::string, std::vector<std::byte>> out;
  std::size_t at = 0;
  while (at + 30 <= zip.size() && u32(at) == 0x04034b50) {
    REQUIRE(u16(at + 8) == 0);  // stored
    const std::size_t size = u32(at + 18), name_length = u16(at + 26), extra = u16(at + 28);
    const auto name_at = zip.begin() + static_cast<std::ptrdiff_t>(at + 30);
    std::string name(reinterpret_cast<const char*>(&*name_at), name_length);
    const auto data = name_at + static_cast<std::ptrdiff_t>(name_length + extra);
    REQUIRE(static_cast<std::size_t>(zip.end() - data) >= size);
    out[name] = std::vector<std::byte>(data, data + static_cast<std::ptrdiff_t>(size));
    at = static_cast<std::size_t>(data - zip.begin()) + size;
  }
  return out;
}

/// The values of a float32 .npy (after its header).
std::vector<float> npy_floats(const std::vector<std::byte>& npy) {
  REQUIRE(npy.size() >= 10);
  const std::size_t header = 10 + (static_cast<std::size_t>(npy[8]) | static_cast<std::size_t>(npy[9]) << 8);
  REQUIRE((npy.size() - header) % sizeof(float) == 0);
  std::vector<float> v((npy.size() - header) / sizeof(float));
  std::memcpy(v.data(), npy.data() + header, v.size() * sizeof(float));
  return v;
}

/// The text of a uint8 .npy (meta.json).
std::string npy_chars(const std::vector<std::byte>& npy) {
  REQUIRE(npy.size() >= 10);
  const std::size_t header = 10 + (static_cast<std::size_t>(npy[8]) | static_cast<std::size_t>(npy[9]) << 8);
  return std::string(reinterpret_cast<const char*>(npy.data()) + header, npy.size() - header);
}

/// The float values of array `name` in the archive `zip`.
std::vector<float> array_values(const std::vector<std::byte>& zip, const std::string& name) {
  const auto entries = zip_entries(zip);
  const auto it = entries.find(name + ".npy");
  REQUIRE_MESSAGE(it != entries.end(), name);
  return npy_floats(it->second);
}

void check_has(const io::NpzWriter& w, std::initializer_list<const char*> names) {
  for (const char* name : names) CHECK_MESSAGE(w.has(name), name);
}

/// The first parameter of layer `layer` in the network's flat vector, from its walk.
template <class Net>
std::size_t layer_offset(const Net& net, const std::string& layer) {
  std::size_t offset = net.parameter_count;
  net.for_each_layer([&](const LayerSite& site, const auto&) {
    if (site.name == layer) offset = site.offset;
  });
  REQUIRE_MESSAGE(offset < net.parameter_count, layer);
  return offset;
}

template <class Net>
nlohmann::ordered_json layers_meta(const Net& net) {
  io::NpzWriter w;
  nlohmann::ordered_json meta;
  train::add_network_arrays(w, net, meta);
  return meta["layers"];
}

}  // namespace

TEST_CASE("the reference network's arrays, named by block, in parameter order") {
  const GraphQNetwork<40, 8, 3, float, DuelingHead<3>> net(1, 7);
  io::NpzWriter w;
  nlohmann::ordered_json meta;
  train::add_network_arrays(w, net, meta);
  std::vector<std::string> names;
  for (const auto& l : meta["layers"]) names.push_back(l["name"]);
  CHECK(names == std::vector<std::string>{"encoder.0", "encoder.1", "graph_conv", "graph_fc.0", "policy.0",
                                          "policy.1", "head"});
  const auto& layers = meta["layers"];
  CHECK(layers[0]["in"] == 8);
  CHECK(layers[2]["kind"] == "graph_conv");
  CHECK(layers[2]["bias"] == false);
  CHECK(layers[2]["aggregation"] == "dense");
  CHECK(layers[4]["in"] == 64);  // [graph block, encoder]
  CHECK(layers[6]["kind"] == "dueling_head");
  CHECK(layers[6]["out"] == 3);
  CHECK(layers[6].dump() ==
        R"({"name":"head","kind":"dueling_head","in":32,"out":3,"bias":true,"activation":"identity"})");
  check_has(w, {"encoder.0.weight", "encoder.0.bias", "encoder.1.weight", "graph_conv.weight", "graph_fc.0.bias",
                "policy.1.weight", "head.value.weight", "head.advantage.bias"});
  CHECK_FALSE(w.has("graph_conv.bias"));
  CHECK(w.size() == 15 + 4);  // the parameter arrays and the example batch
  CHECK(layer_offset(net, "encoder.1") == 8 * 32 + 32);
}

TEST_CASE("another composition: biased CSR graph conv, two graph FC layers, three policy layers") {
  const GraphQNetwork<6, 4, 2, float, PlainHead<2>, Other> net(1, 3);
  const auto layers = layers_meta(net);
  REQUIRE(layers.size() == 8);
  CHECK(layers[1]["name"] == "graph_conv");
  CHECK(layers[1]["bias"] == true);
  CHECK(layers[1]["aggregation"] == "csr");
  CHECK(layers[3]["name"] == "graph_fc.1");
  CHECK(layers[3]["activation"] == "identity");
  CHECK(layers[4]["name"] == "policy.0");
  CHECK(layers[4]["in"] == 12 + 16);
  CHECK(layers[6]["name"] == "policy.2");
  CHECK(layers[7]["name"] == "head");
  CHECK(layers[7]["kind"] == "dense");
  CHECK(layers[7]["activation"] == "identity");

  const GraphQNetwork<6, 4, 3, float, PlainHead<3>, SelfLoopArchitecture> blind(1, 3);
  CHECK(layers_meta(blind)[2]["aggregation"] == "self_loops");
}

TEST_CASE("graph attention and GraphSAGE in the graph layer's slot: their options in meta.json") {
  const GraphQNetwork<40, 8, 3, float, DuelingHead<3>, GatArchitecture> gat(1, 5);
  const auto g = layers_meta(gat);
  REQUIRE(g.size() == 7);
  CHECK(g[2].dump() == R"({"name":"graph_conv","kind":"graph_attention","in":32,"out":32,"bias":true,)"
                       R"("activation":"relu","aggregation":"dense","heads":4,"combine":"mean"})");

  const GraphQNetwork<40, 8, 3, float, PlainHead<3>, SageArchitecture> sage(1, 5);
  const auto s = layers_meta(sage);
  REQUIRE(s.size() == 7);
  CHECK(s[2].dump() == R"({"name":"graph_conv","kind":"graph_sage","in":32,"out":32,"bias":true,)"
                       R"("activation":"relu","aggregation":"dense","reduce":"mean","root":true,"normalize":false})");

  const GraphQNetwork<6, 4, 2, float, PlainHead<2>, grl_test::Concat4Architecture> concat(1, 3);
  const auto c = layers_meta(concat);
  CHECK(c[2]["combine"] == "concat");
  CHECK(c[2]["out"] == 8);
  CHECK(c[2]["aggregation"] == "csr");
  const GraphQNetwork<6, 4, 2, float, PlainHead<2>, grl_test::SumNoRootArchitecture> sum(1, 3);
  const auto n = layers_meta(sum);
  CHECK(n[2]["reduce"] == "sum");
  CHECK(n[2]["root"] == false);
  CHECK(n[2]["normalize"] == true);
}

TEST_CASE("the attention and SAGE arrays under PyG's names, in PyTorch's orientation") {
  const GraphQNetwork<6, 4, 3, float, PlainHead<3>, GatArchitecture> gat(1, 9);
  io::NpzWriter w;
  nlohmann::ordered_json meta;
  train::add_network_arrays(w, gat, meta);
  check_has(w, {"graph_conv.lin.weight", "graph_conv.att_src", "graph_conv.att_dst", "graph_conv.bias"});
  CHECK_FALSE(w.has("graph_conv.weight"));
  const auto zip = w.serialise();
  const auto p = gat.parameters();
  const std::size_t o = layer_offset(gat, "graph_conv");
  const auto lin = array_values(zip, "graph_conv.lin.weight");  // W is 32 x 128 in grl
  REQUIRE(lin.size() == 128 * 32);
  for (int c = 0; c < 128; c += 17)
    for (int i = 0; i < 32; ++i) CHECK(lin[c * 32 + i] == p[o + i * 128 + c]);
  const auto src = array_values(zip, "graph_conv.att_src");
  const auto dst = array_values(zip, "graph_conv.att_dst");
  REQUIRE(src.size() == 128);
  REQUIRE(dst.size() == 128);
  CHECK(src[0] == p[o + 32 * 128]);
  CHECK(dst[127] == p[o + 32 * 128 + 2 * 128 - 1]);
  CHECK(array_values(zip, "graph_conv.bias")[0] == p[o + 32 * 128 + 2 * 128]);

  const GraphQNetwork<6, 4, 3, float, PlainHead<3>, SageArchitecture> sage(1, 9);
  io::NpzWriter ws;
  nlohmann::ordered_json ms;
  train::add_network_arrays(ws, sage, ms);
  check_has(ws, {"graph_conv.lin_l.weight", "graph_conv.lin_l.bias", "graph_conv.lin_r.weight"});
  CHECK_FALSE(ws.has("graph_conv.lin_r.bias"));
  const auto zs = ws.serialise();
  const auto q = sage.parameters();
  const std::size_t so = layer_offset(sage, "graph_conv");
  const auto root = array_values(zs, "graph_conv.lin_r.weight");
  REQUIRE(root.size() == 32 * 32);
  for (int c = 0; c < 32; c += 5)
    for (int i = 0; i < 32; ++i) CHECK(root[c * 32 + i] == q[so + 32 * 32 + i * 32 + c]);
  CHECK(array_values(zs, "graph_conv.lin_l.bias")[0] == q[so + 2 * 32 * 32]);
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
  const auto p = net.parameters();
  // encoder.0: W is 4 x 16 row-major in grl; the array is 16 x 4.
  const auto enc = array_values(zip, "encoder.0.weight");
  REQUIRE(enc.size() == 16 * 4);
  for (int o = 0; o < 16; ++o)
    for (int i = 0; i < 4; ++i) CHECK(enc[o * 4 + i] == p[i * 16 + o]);
  // The head: W is 6 x (1 + 3), column 0 the value stream; then b (4).
  const std::size_t h = layer_offset(net, "head");
  CHECK(h + 6 * 4 + 4 == net.parameter_count);
  const auto value = array_values(zip, "head.value.weight");
  const auto adv = array_values(zip, "head.advantage.weight");
  REQUIRE(value.size() == 6);
  REQUIRE(adv.size() == 3 * 6);
  for (int i = 0; i < 6; ++i) {
    CHECK(value[i] == p[h + i * 4]);
    for (int a = 0; a < 3; ++a) CHECK(adv[a * 6 + i] == p[h + i * 4 + 1 + a]);
  }
  CHECK(array_values(zip, "head.value.bias") == std::vector<float>{p[h + 24]});
  CHECK(array_values(zip, "head.advantage.bias") == std::vector<float>{p[h + 25], p[h + 26], p[h + 27]});
}

// data/d3qn_main_checkpoint.grl was written by grl-train before the export read the network's
// parameter walk (`grl-train --algo d3qn --seed 3 --episodes 1 --test-episodes 0 --set
// replay_capacity=64 --set random_steps=40 --set replay_start_size=40 --set update_interval=2
// --set target_update_interval=20 --set scenario.horizon=300`: 300 steps, 131 updates), and
// data/d3qn_main_export.npz is that grl-train's --export of it. Loading the checkpoint and
// exporting it now must give the same arrays: the checkpoint's layout and the names, shapes
// and orientation of every block are those of the earlier grl-train.
TEST_CASE("a checkpoint of an earlier grl-train loads, and exports to the arrays that grl-train wrote") {
  const std::filesystem::path data = GRL_TRAIN_DATA_DIR;
  AgentParameters p;  // hyper-parameters are not in a checkpoint; a small replay keeps the test light
  p.replay_capacity = 100;
  D3QN agent(p);
  load_checkpoint(agent, data / "d3qn_main_checkpoint.grl");
  CHECK(agent.steps() == 300);
  CHECK(agent.updates() == 131);

  io::NpzWriter w;
  nlohmann::ordered_json meta;
  train::add_network_arrays(w, agent.network(), meta);
  const auto now = zip_entries(w.serialise());
  const auto before = zip_entries(io::read_file_bytes(data / "d3qn_main_export.npz"));
  REQUIRE(before.size() == now.size() + 1);  // + its meta.json
  const auto& text = before.at("meta.json.npy");
  const auto old_meta = nlohmann::json::parse(npy_chars(text));
  CHECK(old_meta["shape_signature"] == agent.shape_signature());
  CHECK(nlohmann::json::parse(meta["layers"].dump()) == old_meta["layers"]);
  for (const auto& [name, bytes] : now) {
    INFO(name);
    REQUIRE(before.count(name) == 1);
    if (name == "example.q.npy") {
      // Q is computed again: the same to rounding (a build without FMA may differ in the last bits).
      const auto q = npy_floats(bytes), q_before = npy_floats(before.at(name));
      REQUIRE(q.size() == q_before.size());
      for (std::size_t i = 0; i < q.size(); ++i) CHECK(std::abs(q[i] - q_before[i]) <= 1e-5f * (1 + std::abs(q_before[i])));
    } else {
      CHECK(bytes == before.at(name));  // parameters bit for bit, the example batch too
    }
  }
}
