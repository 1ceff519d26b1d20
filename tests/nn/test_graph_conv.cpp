// GraphConv: a hand-computed 4-node graph, finite-difference gradients on both aggregation
// paths (including a non-symmetric Â, so backward must use Âᵀ), and dense == CSR on random
// graphs of several sizes and densities.

#include "graph_fixtures.hpp"
#include "layer_gradient_check.hpp"

#include <grl/graph/batch.hpp>
#include <grl/nn/graph_conv.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using grl::DenseAggregation;
using grl::GraphConvLayer;
using grl::Identity;
using grl::NoBias;
using grl::ReLU;
using grl::SelfLoopAggregation;
using grl::SparseAggregation;
using grl::Trainable;
using grl::WithBias;

TEST_CASE_TEMPLATE("GraphConv on a hand-computed 4-node graph with an isolated node", Agg,
                   DenseAggregation, SparseAggregation) {
  // Path 0-1-2 plus node 3 alone, self-loops on all four: degrees 2, 3, 2, 1.
  grl::GraphObservation<4, 2, double> obs;
  for (int i = 0; i < 4; ++i) obs.adjacency(i, i) = 1;
  obs.adjacency(0, 1) = obs.adjacency(1, 0) = 1;
  obs.adjacency(1, 2) = obs.adjacency(2, 1) = 1;
  obs.features << 1, 0,  //
      0, 1,              //
      2, 2,              //
      3, -1;
  grl::GraphBatch<4, 2, double> batch(1, grl::AdjacencyForms::both);
  batch.set_graph(0, obs);

  // W = [[1, 2], [0, -1]], b = [0, -1].
  std::vector<double> p = {1, 2, 0, -1, 0, -1};
  GraphConvLayer<2, 2, ReLU, WithBias, Agg, double, Trainable> conv(4);
  const double* y = conv.forward(p.data(), batch.features_data(), 4, batch.adjacency());

  // H = Â X with Â = [[1/2, 1/√6, 0, 0], [1/√6, 1/3, 1/√6, 0], [0, 1/√6, 1/2, 0], [0, 0, 0, 1]]:
  // H0 = [1/2, 1/√6], H1 = [3/√6, 1/3 + 2/√6], H2 = [1, 1 + 1/√6], H3 = [3, -1].
  // Z = H W + b = [h0, 2 h0 - h1 - 1]; Y = ReLU(Z).
  const double s6 = std::sqrt(6.0);
  const double expected[8] = {0.5, 0.0,                      // 1 - 1/√6 - 1 < 0
                              3 / s6, 4 / s6 - 1.0 / 3 - 1,  // > 0
                              1.0, 0.0,                      // 1 - 1/√6 - 1 < 0
                              3.0, 6.0};
  for (int k = 0; k < 8; ++k) CHECK(y[k] == doctest::Approx(expected[k]).epsilon(1e-14));
  const double* h = conv.aggregated();
  CHECK(h[2] == doctest::Approx(3 / s6).epsilon(1e-14));
  CHECK(h[3] == doctest::Approx(1.0 / 3 + 2 / s6).epsilon(1e-14));
}

TEST_CASE_TEMPLATE("GraphConv gradients match finite differences", L,
                   GraphConvLayer<4, 6, ReLU, NoBias, DenseAggregation, double, Trainable>,
                   GraphConvLayer<4, 6, ReLU, NoBias, SparseAggregation, double, Trainable>,
                   GraphConvLayer<8, 3, Identity, WithBias, DenseAggregation, double, Trainable>,
                   GraphConvLayer<8, 3, Identity, WithBias, SparseAggregation, double, Trainable>,
                   GraphConvLayer<32, 32, ReLU, WithBias, DenseAggregation, double, Trainable>,
                   GraphConvLayer<32, 32, ReLU, WithBias, SparseAggregation, double, Trainable>,
                   GraphConvLayer<4, 6, ReLU, WithBias, SelfLoopAggregation, double, Trainable>) {
  constexpr int In = L::input_width;
  grl::Rng rng(5);
  grl::GraphBatch<7, In, double> batch(3, grl::AdjacencyForms::both);
  for (int b = 0; b < 3; ++b) batch.set_graph(b, grl_test::random_observation<7, In, double>(rng, 0.4));
  grl_test::check_layer_gradients<L>(batch.rows(), batch.adjacency(), 31);
}

TEST_CASE_TEMPLATE("GraphConv backward uses the transpose of a non-symmetric Â", Agg,
                   DenseAggregation, SparseAggregation) {
  // A directed 5-node matrix with arbitrary weights, in both forms.
  const int n = 5;
  std::vector<int> rows, cols;
  std::vector<double> vals, dense(n * n, 0.0);
  grl::Rng rng(77);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i == j || rng.uniform01() < 0.4) {
        rows.push_back(i);
        cols.push_back(j);
        vals.push_back(rng.uniform(-1, 1));
        dense[j * n + i] = vals.back();  // column-major
      }
  const auto csr = grl::CsrMatrix<double>::from_sorted_triplets(n, rows, cols, vals);
  auto adj = grl::AdjacencyView<double>::from_csr(csr);
  adj.dense = dense.data();
  adj.dense_stride = n * n;
  grl_test::check_layer_gradients<GraphConvLayer<3, 4, Identity, NoBias, Agg, double, Trainable>>(
      n, adj, 41);
  // And both forms describe the same matrix: forward and backward agree.
  using D = GraphConvLayer<3, 4, Identity, NoBias, DenseAggregation, double, Trainable>;
  using S = GraphConvLayer<3, 4, Identity, NoBias, SparseAggregation, double, Trainable>;
  D d(n);
  S sp(n);
  std::vector<double> p(D::parameter_count), gd(p.size()), gs(p.size());
  D::init_parameters(p.data(), rng);
  const auto x = grl_test::random_vector(n * 3, 5), dy = grl_test::random_vector(n * 4, 6);
  const double* yd = d.forward(p.data(), x.data(), n, adj);
  const double* ys = sp.forward(p.data(), x.data(), n, adj);
  for (int k = 0; k < n * 4; ++k) CHECK(yd[k] == doctest::Approx(ys[k]).epsilon(1e-14));
  const double* dxd = d.backward(p.data(), gd.data(), dy.data());
  const double* dxs = sp.backward(p.data(), gs.data(), dy.data());
  for (int k = 0; k < n * 3; ++k) CHECK(dxd[k] == doctest::Approx(dxs[k]).epsilon(1e-14));
}

namespace {

template <int N>
void dense_and_csr_agree(double density, std::uint64_t seed) {
  constexpr int F = 16;
  grl::Rng rng(seed);
  grl::GraphBatch<N, F, double> batch(2, grl::AdjacencyForms::both);
  for (int b = 0; b < 2; ++b) batch.set_graph(b, grl_test::random_observation<N, F, double>(rng, density));
  using D = GraphConvLayer<F, 8, ReLU, WithBias, DenseAggregation, double, Trainable>;
  using S = GraphConvLayer<F, 8, ReLU, WithBias, SparseAggregation, double, Trainable>;
  D dense(batch.rows());
  S sparse(batch.rows());
  std::vector<double> p(D::parameter_count);
  D::init_parameters(p.data(), rng);
  const double* yd = dense.forward(p.data(), batch.features_data(), batch.rows(), batch.adjacency());
  const double* ys = sparse.forward(p.data(), batch.features_data(), batch.rows(), batch.adjacency());
  const auto dy = grl_test::random_vector(static_cast<std::size_t>(batch.rows()) * 8, seed + 1);
  std::vector<double> gd(p.size()), gs(p.size());
  const double* dxd = dense.backward(p.data(), gd.data(), dy.data());
  const double* dxs = sparse.backward(p.data(), gs.data(), dy.data());
  double worst = 0;
  for (int k = 0; k < batch.rows() * 8; ++k) worst = std::max(worst, std::abs(yd[k] - ys[k]));
  for (int k = 0; k < batch.rows() * F; ++k) worst = std::max(worst, std::abs(dxd[k] - dxs[k]));
  for (std::size_t k = 0; k < p.size(); ++k) worst = std::max(worst, std::abs(gd[k] - gs[k]));
  CHECK(worst < 1e-12);
}

}  // namespace

TEST_CASE("dense and CSR aggregation agree on random graphs of several sizes and densities") {
  for (double density : {0.0, 0.05, 0.3, 1.0}) {
    dense_and_csr_agree<1>(density, 1);
    dense_and_csr_agree<5>(density, 2);
    dense_and_csr_agree<40>(density, 3);
    dense_and_csr_agree<67>(density, 4);
  }
}

TEST_CASE("SelfLoopAggregation: each present node sees only itself, whatever its edges") {
  // The same graphs with and without their edges between nodes: self-loop aggregation gives
  // what dense aggregation gives on the edge-free graph (Â = I on present nodes, 0 elsewhere).
  grl::Rng rng(17);
  constexpr int N = 9, In = 4, Out = 5;
  grl::GraphBatch<N, In, double> with_edges(2), loops_only(2);
  for (int b = 0; b < 2; ++b) {
    auto obs = grl_test::random_observation<N, In, double>(rng, 0.6, 0.3);
    with_edges.set_graph(b, obs);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j)
        if (i != j) obs.adjacency(i, j) = 0;
    loops_only.set_graph(b, obs);
  }
  std::vector<double> p(GraphConvLayer<In, Out, Identity, WithBias, DenseAggregation, double, Trainable>::parameter_count);
  for (auto& v : p) v = rng.uniform(-1, 1);
  GraphConvLayer<In, Out, Identity, WithBias, SelfLoopAggregation, double, Trainable> self(2 * N);
  GraphConvLayer<In, Out, Identity, WithBias, DenseAggregation, double, Trainable> dense(2 * N);
  const double* y_self = self.forward(p.data(), with_edges.features_data(), 2 * N, with_edges.adjacency());
  const double* y_dense = dense.forward(p.data(), loops_only.features_data(), 2 * N, loops_only.adjacency());
  int empty_rows = 0;
  for (int r = 0; r < 2 * N; ++r) {
    const bool present = with_edges.adjacency().dense_block(r / N)[(r % N) * N + r % N] != 0.0;
    empty_rows += present ? 0 : 1;
    for (int c = 0; c < Out; ++c) {
      CHECK(y_self[r * Out + c] == doctest::Approx(y_dense[r * Out + c]).epsilon(1e-14));
      if (!present) CHECK(self.aggregated()[r * In + c % In] == 0.0);  // no input, only the bias
    }
  }
  CHECK(empty_rows > 0);  // the case of absent nodes was exercised
}

TEST_CASE("GraphConv rejects rows that do not match the graphs, or a missing form") {
  grl::GraphBatch<4, 2, double> batch(2, grl::AdjacencyForms::both);
  GraphConvLayer<2, 2, ReLU, NoBias, SparseAggregation, double, Trainable> conv(8);
  std::vector<double> p(4), x(16);
  CHECK_THROWS_WITH_AS(conv.forward(p.data(), x.data(), 5, batch.adjacency()),
                       doctest::Contains("rows = 5"), std::invalid_argument);
  const std::vector<double> dense(16, 0.0);
  CHECK_THROWS_WITH_AS(conv.forward(p.data(), x.data(), 4, grl::AdjacencyView<double>::from_dense(4, dense.data())),
                       doctest::Contains("no CSR form"), std::invalid_argument);
}
