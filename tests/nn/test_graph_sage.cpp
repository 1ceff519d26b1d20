// GraphSage: a hand-computed 5-slot graph (mean and sum, root weight or not, L2 normalised),
// self-loops left out of the neighbourhood, empty slots exact zero rows; finite-difference
// gradients of every parameter and input, dense and CSR, over the options; dense == CSR on
// random graphs; the errors for a wrong batch.

#include "graph_fixtures.hpp"
#include "layer_gradient_check.hpp"

#include <grl/graph/batch.hpp>
#include <grl/nn/graph_sage.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using grl::DenseAggregation;
using grl::GraphSageLayer;
using grl::Identity;
using grl::L2Normalize;
using grl::Mean;
using grl::NoBias;
using grl::NoNormalize;
using grl::NoRootWeight;
using grl::ReLU;
using grl::RootWeight;
using grl::SparseAggregation;
using grl::Sum;
using grl::Trainable;
using grl::WithBias;

namespace {

// Path 0-1-2, node 3 alone (self-loop only), slot 4 empty but with non-zero features (as the
// encoder's output is on empty slots); self-loops on the present nodes 0..3.
grl::GraphBatch<5, 2, double> five_slot_batch() {
  grl::GraphObservation<5, 2, double> obs;
  for (int i = 0; i < 4; ++i) obs.adjacency(i, i) = 1;
  obs.adjacency(0, 1) = obs.adjacency(1, 0) = 1;
  obs.adjacency(1, 2) = obs.adjacency(2, 1) = 1;
  obs.features << 0, 0,  //
      1, -2,             //
      2, 1,              //
      -1, 3,             //
      5, 5;
  grl::GraphBatch<5, 2, double> batch(1, grl::AdjacencyForms::both);
  batch.set_graph(0, obs);
  return batch;
}

template <class Layer>
std::vector<double> run(const std::vector<double>& p) {
  auto batch = five_slot_batch();
  Layer sage(5);
  REQUIRE(p.size() == Layer::parameter_count);
  const double* y = sage.forward(p.data(), batch.features_data(), 5, batch.adjacency());
  return std::vector<double>(y, y + 10);
}

void check_rows(const std::vector<double>& y, const double (&expected)[5][2]) {
  for (int i = 0; i < 5; ++i)
    for (int c = 0; c < 2; ++c) CHECK(y[2 * i + c] == doctest::Approx(expected[i][c]).epsilon(1e-14));
}

}  // namespace

TEST_CASE_TEMPLATE("GraphSage on a hand-computed graph: mean, sum, root weight, L2 normalisation", Agg,
                   DenseAggregation, SparseAggregation) {
  // W_neigh = I, W_root = [[0, 1], [1, 0]] (swaps the two features), b = (0.5, -0.5).
  const std::vector<double> w_neigh = {1, 0, 0, 1}, w_root = {0, 1, 1, 0}, b = {0.5, -0.5};
  std::vector<double> p = w_neigh;
  p.insert(p.end(), w_root.begin(), w_root.end());
  p.insert(p.end(), b.begin(), b.end());
  // Neighbours without the self-loop: N(0) = {1}, N(1) = {0, 2}, N(2) = {1}, N(3) = {}.
  //   mean: (1, -2), (1, 0.5), (1, -2), (0, 0);  root term swap(x_i): (0, 0), (-2, 1), (1, 2), (3, -1)
  // z = mean + root + b; slot 4 is empty: 0.
  const double mean_root[5][2] = {{1.5, -2.5}, {-0.5, 1}, {2.5, -0.5}, {3.5, -1.5}, {0, 0}};
  check_rows(run<GraphSageLayer<2, 2, Mean, Identity, WithBias, Agg, RootWeight, NoNormalize, double, Trainable>>(p),
             mean_root);
  // Sum: node 1 sums (0, 0) + (2, 1) = (2, 1); every other node has at most one neighbour.
  const double sum_root[5][2] = {{1.5, -2.5}, {0.5, 1.5}, {2.5, -0.5}, {3.5, -1.5}, {0, 0}};
  check_rows(run<GraphSageLayer<2, 2, Sum, Identity, WithBias, Agg, RootWeight, NoNormalize, double, Trainable>>(p),
             sum_root);
  // Without the root weight: z = mean + b (node 3, a present node without neighbours, is b).
  std::vector<double> pn = w_neigh;
  pn.insert(pn.end(), b.begin(), b.end());
  const double mean_only[5][2] = {{1.5, -2.5}, {1.5, 0}, {1.5, -2.5}, {0.5, -0.5}, {0, 0}};
  check_rows(run<GraphSageLayer<2, 2, Mean, Identity, WithBias, Agg, NoRootWeight, NoNormalize, double, Trainable>>(pn),
             mean_only);
  // L2 normalised, then ReLU: z / ||z|| of mean_root, negatives cut.
  double normalised[5][2] = {};
  for (int i = 0; i < 4; ++i) {
    const double norm = std::hypot(mean_root[i][0], mean_root[i][1]);
    for (int c = 0; c < 2; ++c) normalised[i][c] = std::max(0.0, mean_root[i][c] / norm);
  }
  check_rows(run<GraphSageLayer<2, 2, Mean, ReLU, WithBias, Agg, RootWeight, L2Normalize, double, Trainable>>(p),
             normalised);
}

namespace {

template <class L>
void check_on_random_batch(std::uint64_t seed) {
  constexpr int In = L::input_width;
  grl::Rng rng(seed);
  grl::GraphBatch<7, In, double> batch(3, grl::AdjacencyForms::both);
  for (int b = 0; b < 3; ++b) batch.set_graph(b, grl_test::random_observation<7, In, double>(rng, 0.4));
  grl_test::check_layer_gradients<L>(batch.rows(), batch.adjacency(), seed + 10);
}

template <class Reduce, class Act, class Bias, class Agg, class Root, class Norm>
using Sage = GraphSageLayer<4, 3, Reduce, Act, Bias, Agg, Root, Norm, double, Trainable>;

}  // namespace

TEST_CASE_TEMPLATE("GraphSage gradients match finite differences (dense)", L,
                   Sage<Mean, ReLU, WithBias, DenseAggregation, RootWeight, NoNormalize>,
                   Sage<Sum, Identity, NoBias, DenseAggregation, RootWeight, NoNormalize>,
                   Sage<Mean, Identity, WithBias, DenseAggregation, NoRootWeight, NoNormalize>,
                   Sage<Mean, Identity, WithBias, DenseAggregation, RootWeight, L2Normalize>,
                   Sage<Sum, ReLU, WithBias, DenseAggregation, NoRootWeight, L2Normalize>) {
  check_on_random_batch<L>(3);
}

TEST_CASE_TEMPLATE("GraphSage gradients match finite differences (CSR)", L,
                   Sage<Mean, ReLU, WithBias, SparseAggregation, RootWeight, NoNormalize>,
                   Sage<Sum, Identity, NoBias, SparseAggregation, RootWeight, NoNormalize>,
                   Sage<Mean, Identity, WithBias, SparseAggregation, NoRootWeight, NoNormalize>,
                   Sage<Mean, Identity, WithBias, SparseAggregation, RootWeight, L2Normalize>,
                   Sage<Sum, ReLU, WithBias, SparseAggregation, NoRootWeight, L2Normalize>) {
  check_on_random_batch<L>(5);
}

TEST_CASE_TEMPLATE("GraphSage gradients at the reference width (32 -> 32)", Agg, DenseAggregation,
                   SparseAggregation) {
  check_on_random_batch<GraphSageLayer<32, 32, Mean, ReLU, WithBias, Agg, RootWeight, NoNormalize, double, Trainable>>(7);
}

TEST_CASE_TEMPLATE("GraphSage gives empty slots exact zero rows and no gradient", Agg, DenseAggregation,
                   SparseAggregation) {
  auto batch = five_slot_batch();
  using L = GraphSageLayer<2, 3, Mean, Identity, WithBias, Agg, RootWeight, L2Normalize, double, Trainable>;
  L sage(5);
  std::vector<double> p(L::parameter_count, 0.3);
  const double* y = sage.forward(p.data(), batch.features_data(), 5, batch.adjacency());
  for (int c = 0; c < 3; ++c) CHECK(y[4 * 3 + c] == 0.0);
  CHECK(y[3 * 3] != 0.0);  // node 3 is present (self-loop only): act(W_root x_3 + b)
  std::vector<double> g(p.size());
  const std::vector<double> dy(15, 1.0);
  const double* dx = sage.backward(p.data(), g.data(), dy.data());
  for (int k = 0; k < 10; ++k) REQUIRE(std::isfinite(dx[k]));
  CHECK(dx[8] == 0.0);
  CHECK(dx[9] == 0.0);
}

namespace {

template <int N>
void dense_and_csr_agree(double density, std::uint64_t seed) {
  constexpr int F = 6, Out = 5;
  grl::Rng rng(seed);
  grl::GraphBatch<N, F, double> batch(2, grl::AdjacencyForms::both);
  for (int b = 0; b < 2; ++b) batch.set_graph(b, grl_test::random_observation<N, F, double>(rng, density));
  using D = GraphSageLayer<F, Out, Mean, ReLU, WithBias, DenseAggregation, RootWeight, L2Normalize, double, Trainable>;
  using S = GraphSageLayer<F, Out, Mean, ReLU, WithBias, SparseAggregation, RootWeight, L2Normalize, double, Trainable>;
  D dense(batch.rows());
  S sparse(batch.rows());
  std::vector<double> p(D::parameter_count);
  D::init_parameters(p.data(), rng);
  const double* yd = dense.forward(p.data(), batch.features_data(), batch.rows(), batch.adjacency());
  const double* ys = sparse.forward(p.data(), batch.features_data(), batch.rows(), batch.adjacency());
  const auto dy = grl_test::random_vector(static_cast<std::size_t>(batch.rows()) * Out, seed + 1);
  std::vector<double> gd(p.size()), gs(p.size());
  const double* dxd = dense.backward(p.data(), gd.data(), dy.data());
  const double* dxs = sparse.backward(p.data(), gs.data(), dy.data());
  double worst = 0;
  for (int k = 0; k < batch.rows() * Out; ++k) worst = std::max(worst, std::abs(yd[k] - ys[k]));
  for (int k = 0; k < batch.rows() * F; ++k) worst = std::max(worst, std::abs(dxd[k] - dxs[k]));
  for (std::size_t k = 0; k < p.size(); ++k) worst = std::max(worst, std::abs(gd[k] - gs[k]));
  CHECK(worst < 1e-12);
}

}  // namespace

TEST_CASE("GraphSage: dense and CSR agree on random graphs of several sizes and densities") {
  for (double density : {0.0, 0.05, 0.3, 1.0}) {
    dense_and_csr_agree<1>(density, 1);
    dense_and_csr_agree<5>(density, 2);
    dense_and_csr_agree<40>(density, 3);
    dense_and_csr_agree<67>(density, 4);
  }
}

TEST_CASE("GraphSage rejects rows that do not match the graphs, or a missing form") {
  grl::GraphBatch<4, 2, double> batch(2, grl::AdjacencyForms::dense);
  GraphSageLayer<2, 2, Mean, ReLU, WithBias, SparseAggregation, RootWeight, NoNormalize, double, Trainable> sage(8);
  std::vector<double> p(sage.parameter_count), x(16);
  CHECK_THROWS_WITH_AS(sage.forward(p.data(), x.data(), 7, batch.adjacency()), doctest::Contains("rows = 7"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(sage.forward(p.data(), x.data(), 8, batch.adjacency()), doctest::Contains("no CSR form"),
                       std::invalid_argument);
  CHECK(sage.describe() == "GraphSage 2x2 mean root nonorm bias relu csr");
}
