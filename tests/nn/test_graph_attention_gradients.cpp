// GraphAttention backward against central finite differences (double): every parameter (W,
// a_src, a_dst, bias) and every input, dense and CSR, one and several heads, Concat and Mean,
// with and without bias, ReLU and Identity; on batches of random graphs with empty slots, and
// on a directed graph (non-symmetric pattern, so backward must route ds to sources and dt to
// destinations, not assume symmetry). Tolerances: check_gradient's 1e-6 (relative).

#include "graph_fixtures.hpp"
#include "layer_gradient_check.hpp"

#include <grl/graph/batch.hpp>
#include <grl/nn/graph_attention.hpp>

#include <doctest/doctest.h>

#include <vector>

using grl::Concat;
using grl::DenseAggregation;
using grl::GraphAttentionLayer;
using grl::Identity;
using grl::Mean;
using grl::NoBias;
using grl::ReLU;
using grl::SparseAggregation;
using grl::Trainable;
using grl::WithBias;

namespace {

// Biases are 0 after init (PyG); a random bias makes ReLU's kink move and exercises it.
template <class L>
struct WithRandomBias : L {
  using L::L;
  static void init_parameters(double* p, grl::Rng& rng) {
    L::init_parameters(p, rng);
    for (std::size_t k = L::offset_bias; k < L::parameter_count; ++k) p[k] = rng.uniform(-0.3, 0.3);
  }
};

template <class L>
void check_on_random_batch(std::uint64_t seed) {
  constexpr int In = L::input_width;
  grl::Rng rng(seed);
  grl::GraphBatch<7, In, double> batch(3, grl::AdjacencyForms::both);
  for (int b = 0; b < 3; ++b) batch.set_graph(b, grl_test::random_observation<7, In, double>(rng, 0.4));
  grl_test::check_layer_gradients<WithRandomBias<L>>(batch.rows(), batch.adjacency(), seed + 10);
}

template <int In, int Out, int H, class Act, class Comb, class Bias>
using Dense = GraphAttentionLayer<In, Out, H, Act, Comb, Bias, DenseAggregation, double, Trainable>;
template <int In, int Out, int H, class Act, class Comb, class Bias>
using Csr = GraphAttentionLayer<In, Out, H, Act, Comb, Bias, SparseAggregation, double, Trainable>;

}  // namespace

TEST_CASE_TEMPLATE("GraphAttention gradients match finite differences (one head)", L,
                   Dense<4, 6, 1, ReLU, Concat, WithBias>, Csr<4, 6, 1, ReLU, Concat, WithBias>,
                   Dense<5, 3, 1, Identity, Concat, NoBias>, Csr<5, 3, 1, Identity, Concat, NoBias>) {
  check_on_random_batch<L>(3);
}

TEST_CASE_TEMPLATE("GraphAttention gradients match finite differences (several heads, Concat)", L,
                   Dense<4, 6, 3, ReLU, Concat, WithBias>, Csr<4, 6, 3, ReLU, Concat, WithBias>,
                   Dense<3, 8, 4, Identity, Concat, NoBias>, Csr<3, 8, 4, Identity, Concat, NoBias>) {
  check_on_random_batch<L>(5);
}

TEST_CASE_TEMPLATE("GraphAttention gradients match finite differences (several heads, Mean)", L,
                   Dense<4, 5, 3, ReLU, Mean, WithBias>, Csr<4, 5, 3, ReLU, Mean, WithBias>,
                   Dense<6, 4, 2, Identity, Mean, NoBias>, Csr<6, 4, 2, Identity, Mean, NoBias>) {
  check_on_random_batch<L>(7);
}

TEST_CASE_TEMPLATE("GraphAttention gradients at the reference width (32 -> 32, 4 heads)", L,
                   Dense<32, 32, 4, ReLU, Concat, WithBias>, Csr<32, 32, 4, ReLU, Concat, WithBias>,
                   Dense<32, 32, 4, ReLU, Mean, WithBias>) {
  check_on_random_batch<L>(9);
}

TEST_CASE_TEMPLATE("GraphAttention gradients on a directed graph", Agg, DenseAggregation, SparseAggregation) {
  // A directed 6-node pattern with self-loops on nodes 0..4 and node 5 empty; entry values
  // are arbitrary non-zeros (only the pattern matters), in both forms.
  const int n = 6;
  std::vector<int> rows, cols;
  std::vector<double> vals, dense(n * n, 0.0);
  grl::Rng rng(17);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      if (i == j || rng.uniform01() < 0.35) {
        rows.push_back(i);
        cols.push_back(j);
        vals.push_back(rng.uniform(0.5, 2));
        dense[j * n + i] = vals.back();  // column-major
      }
  const auto csr = grl::CsrMatrix<double>::from_sorted_triplets(n, rows, cols, vals);
  auto adj = grl::AdjacencyView<double>::from_csr(csr);
  adj.dense = dense.data();
  adj.dense_stride = n * n;
  using L = GraphAttentionLayer<3, 4, 2, Identity, Concat, WithBias, Agg, double, Trainable>;
  grl_test::check_layer_gradients<WithRandomBias<L>>(n, adj, 23);
}
