// GraphAttention and GraphSage forward against PyTorch: tests/nn/data/gnn_golden.txt holds
// PyG 2.x's GATConv / SAGEConv outputs (float64) for 9-slot graphs in grl's convention (two
// empty slots, one node with only its self-loop), written by scripts/make_gnn_golden.py;
// no Python runs here. Each case runs through the dense and the CSR form, in double and
// float. Tolerances on |y - y_ref| / (1 + |y_ref|): double 1e-14 (measured <= 3.5e-16: the
// rounding of short sums and of exp), float 2e-6 (measured <= 1.6e-7: inputs, parameters
// and arithmetic rounded to float).

#include "golden_file.hpp"

#include <grl/graph/batch.hpp>
#include <grl/nn/graph_attention.hpp>
#include <grl/nn/graph_sage.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#ifndef GRL_GNN_GOLDEN_FILE
#error "GRL_GNN_GOLDEN_FILE must name tests/nn/data/gnn_golden.txt"
#endif

namespace {

using grl_test::golden_int;
using grl_test::GoldenCase;

const std::map<std::string, GoldenCase>& golden() {
  static const auto cases = grl_test::read_golden(GRL_GNN_GOLDEN_FILE);
  return cases;
}

constexpr int N = 9, In = 5;

template <class Layer, class Scalar>
void check_case(const std::string& name, double tolerance) {
  const std::string form = Layer::sparse ? "CSR" : "dense";  // INFO keeps a reference
  INFO("case " << name << ", " << form << ", " << sizeof(Scalar) * 8 << "-bit");
  const GoldenCase& c = golden().at(name);
  constexpr int Out = Layer::output_width;
  REQUIRE(golden_int(c, "nodes") == N);
  REQUIRE(golden_int(c, "in") == In);
  REQUIRE(golden_int(c, "out") == Out);
  grl::GraphObservation<N, In, Scalar> obs;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) obs.adjacency(i, j) = static_cast<std::uint8_t>(c.at("adjacency").at(i * N + j));
    for (int f = 0; f < In; ++f) obs.features(i, f) = static_cast<Scalar>(c.at("x").at(i * In + f));
  }
  grl::GraphBatch<N, In, Scalar> batch(1, grl::AdjacencyForms::both);
  batch.set_graph(0, obs);
  const auto& params = c.at("params");
  REQUIRE(params.size() == Layer::parameter_count);
  const std::vector<Scalar> p(params.begin(), params.end());
  Layer layer(N);
  const Scalar* y = layer.forward(p.data(), batch.features_data(), N, batch.adjacency());
  const auto& expected = c.at("y");
  REQUIRE(expected.size() == static_cast<std::size_t>(N * Out));
  double worst = 0;
  for (int k = 0; k < N * Out; ++k)
    worst = std::max(worst, std::abs(double(y[k]) - expected[k]) / (1 + std::abs(expected[k])));
  CHECK(worst <= tolerance);
}

template <int Out, int Heads, class Combine, class Bias>
void check_gat(const std::string& name) {
  const GoldenCase& c = golden().at(name);
  REQUIRE(golden_int(c, "heads") == Heads);
  REQUIRE(golden_int(c, "concat") == int(std::is_same_v<Combine, grl::Concat>));
  REQUIRE(golden_int(c, "bias") == int(Bias::enabled));
  using grl::DenseAggregation, grl::SparseAggregation, grl::Identity, grl::Trainable, grl::ForwardOnly;
  check_case<grl::GraphAttentionLayer<In, Out, Heads, Identity, Combine, Bias, DenseAggregation, double, Trainable>,
             double>(name, 1e-14);
  check_case<grl::GraphAttentionLayer<In, Out, Heads, Identity, Combine, Bias, SparseAggregation, double, Trainable>,
             double>(name, 1e-14);
  check_case<grl::GraphAttentionLayer<In, Out, Heads, Identity, Combine, Bias, DenseAggregation, float, ForwardOnly>,
             float>(name, 2e-6);
  check_case<grl::GraphAttentionLayer<In, Out, Heads, Identity, Combine, Bias, SparseAggregation, float, ForwardOnly>,
             float>(name, 2e-6);
}

template <int Out, class Reduce, class Root, class Norm, class Bias>
void check_sage(const std::string& name) {
  const GoldenCase& c = golden().at(name);
  REQUIRE(golden_int(c, "mean") == int(std::is_same_v<Reduce, grl::Mean>));
  REQUIRE(golden_int(c, "root") == int(Root::enabled));
  REQUIRE(golden_int(c, "normalize") == int(Norm::enabled));
  REQUIRE(golden_int(c, "bias") == int(Bias::enabled));
  using grl::DenseAggregation, grl::SparseAggregation, grl::Identity, grl::Trainable, grl::ForwardOnly;
  check_case<grl::GraphSageLayer<In, Out, Reduce, Identity, Bias, DenseAggregation, Root, Norm, double, Trainable>,
             double>(name, 1e-14);
  check_case<grl::GraphSageLayer<In, Out, Reduce, Identity, Bias, SparseAggregation, Root, Norm, double, Trainable>,
             double>(name, 1e-14);
  check_case<grl::GraphSageLayer<In, Out, Reduce, Identity, Bias, DenseAggregation, Root, Norm, float, ForwardOnly>,
             float>(name, 2e-6);
  check_case<grl::GraphSageLayer<In, Out, Reduce, Identity, Bias, SparseAggregation, Root, Norm, float, ForwardOnly>,
             float>(name, 2e-6);
}

}  // namespace

TEST_CASE("GraphAttention forward equals PyG's GATConv (PyTorch golden values)") {
  using grl::Concat, grl::Mean, grl::WithBias, grl::NoBias;
  check_gat<6, 1, Concat, WithBias>("gat_h1_concat_bias");
  check_gat<6, 3, Concat, WithBias>("gat_h3_concat_bias");
  check_gat<4, 3, Mean, WithBias>("gat_h3_mean_bias");
  check_gat<4, 2, Concat, NoBias>("gat_h2_concat_nobias");
}

TEST_CASE("GraphSage forward equals PyG's SAGEConv without self-loops (PyTorch golden values)") {
  using grl::Mean, grl::Sum, grl::RootWeight, grl::NoRootWeight, grl::L2Normalize, grl::NoNormalize;
  using grl::WithBias, grl::NoBias;
  check_sage<4, Mean, RootWeight, NoNormalize, WithBias>("sage_mean_root_bias");
  check_sage<4, Mean, NoRootWeight, NoNormalize, WithBias>("sage_mean_noroot_bias");
  check_sage<4, Sum, RootWeight, NoNormalize, WithBias>("sage_sum_root_bias");
  check_sage<4, Mean, RootWeight, L2Normalize, WithBias>("sage_mean_root_normalize");
  check_sage<3, Mean, RootWeight, NoNormalize, NoBias>("sage_mean_root_nobias");
}

TEST_CASE("the golden file has exactly the cases the tests above check") {
  std::set<std::string> names;
  for (const auto& [name, c] : golden()) names.insert(name);
  const std::set<std::string> checked = {"gat_h1_concat_bias",   "gat_h3_concat_bias",    "gat_h3_mean_bias",
                                         "gat_h2_concat_nobias", "sage_mean_root_bias",   "sage_mean_noroot_bias",
                                         "sage_sum_root_bias",   "sage_mean_root_normalize", "sage_mean_root_nobias"};
  CHECK(names == checked);
  // The graphs follow grl's convention: empty slots 3 and 7 have no entry, node 5 only its self-loop.
  const auto& a = golden().at("gat_h1_concat_bias").at("adjacency");
  double row3 = 0, row5 = 0;
  for (int j = 0; j < N; ++j) {
    row3 += a[3 * N + j];
    row5 += a[5 * N + j];
  }
  CHECK(row3 == 0);
  CHECK(row5 == 1);
  CHECK(a[5 * N + 5] == 1);
}
