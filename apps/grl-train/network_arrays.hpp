#pragma once
// A GraphQNetwork's parameters as named arrays for grl-train --export (export_npz.hpp; the
// names and the metadata are listed there): the network's parameter walk
// (GraphQNetwork::for_each_parameter) names and shapes them, PyTorch's orientation included,
// and an example batch with the network's Q. Free of libsumo, so its tests need only the core
// headers.

#include <grl/graph/observation.hpp>
#include <grl/io/npz.hpp>
#include <grl/core/rng.hpp>
#include <grl/nn/parameter_blocks.hpp>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace grl::train {

/// meta.json's description of a layer of the walk: its name, kind, widths, bias, activation
/// and, for a graph layer, its aggregation and options (PyTorch's side rebuilds it from these);
/// NearestConcat (no parameters) its neighbours k and position column.
template <class Layer>
nlohmann::ordered_json layer_meta(const LayerSite& site) {
  nlohmann::ordered_json j;
  j["name"] = site.name;
  j["kind"] = Layer::kind;
  j["in"] = Layer::input_width;
  j["out"] = Layer::output_width;
  if constexpr (requires { Layer::neighbours; }) {  // NearestConcat: no parameters, no activation
    j["bias"] = false;
    j["activation"] = "identity";
    j["neighbours"] = Layer::neighbours;
    j["position"] = Layer::position_column;
  } else {
    j["bias"] = Layer::has_bias;
    j["activation"] = Layer::activation::name;
  }
  if constexpr (requires { typename Layer::aggregation; }) j["aggregation"] = Layer::aggregation::name;
  if constexpr (requires { typename Layer::combine; }) {
    j["heads"] = Layer::heads;
    j["combine"] = Layer::combine::name;
  }
  if constexpr (requires { typename Layer::reduction; }) {
    j["reduce"] = Layer::reduction::name;
    j["root"] = Layer::has_root;
    j["normalize"] = Layer::normalize;
  }
  return j;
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

/// Adds `net`'s parameters as the arrays of its walk, its layers to meta["layers"], and the
/// example batch with the network's Q values.
template <class Net>
void add_network_arrays(io::NpzWriter& w, const Net& net, nlohmann::ordered_json& meta) {
  static_assert(std::is_same_v<typename Net::scalar_type, float>, "the arrays are float32 ('<f4')");
  constexpr int N = Net::num_nodes, F = Net::num_features, A = Net::num_actions;
  net.for_each_parameter([&](const NamedParameter<const float>& p) { w.add(p.name, p.torch_values(), p.shape()); });
  meta["layers"] = nlohmann::ordered_json::array();
  net.for_each_layer([&]<class Layer>(const LayerSite& site, const Layer&) {
    meta["layers"].push_back(layer_meta<Layer>(site));
  });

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
