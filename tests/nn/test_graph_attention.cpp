// GraphAttention forward: attention weights computed by hand on a 4-node graph (one head,
// two heads under Concat and Mean), exact zero rows and no NaN for empty slots, dense == CSR
// on random graphs, and the errors for a wrong batch.

#include "finite_difference.hpp"
#include "graph_fixtures.hpp"

#include <grl/graph/batch.hpp>
#include <grl/nn/graph_attention.hpp>

#include <doctest/doctest.h>

#include <cmath>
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

// Path 0-1-2 plus node 3 alone, self-loops on all four (present nodes), two features.
grl::GraphBatch<4, 2, double> four_node_batch() {
  grl::GraphObservation<4, 2, double> obs;
  for (int i = 0; i < 4; ++i) obs.adjacency(i, i) = 1;
  obs.adjacency(0, 1) = obs.adjacency(1, 0) = 1;
  obs.adjacency(1, 2) = obs.adjacency(2, 1) = 1;
  obs.features << 0, 0,  //
      1, -2,             //
      2, 1,              //
      -1, 3;
  grl::GraphBatch<4, 2, double> batch(1, grl::AdjacencyForms::both);
  batch.set_graph(0, obs);
  return batch;
}

// The attention of head 0 below, by hand. W = I, a_src = (1, 0), a_dst = (0, 1), so
// s_j = x_j[0] = (0, 1, 2, -1) and t_i = x_i[1] = (0, -2, 1, 3); e_ij = LeakyReLU_0.2(t_i + s_j):
//   node 0, N = {0, 1}:    e = (0, 1)            -> α = (1, e) / (1 + e)
//   node 1, N = {0, 1, 2}: u = (-2, -1, 0), e = (-0.4, -0.2, 0)
//                          -> α = (e^-0.4, e^-0.2, 1) / (e^-0.4 + e^-0.2 + 1)
//   node 2, N = {1, 2}:    e = (2, 3)            -> α = (1, e) / (1 + e)
//   node 3, N = {3}:       α = 1
// out_i = Σ_j α_ij x_j (x_0 = 0 drops out).
struct HandAttention {
  double e = std::exp(1.0);
  double a01 = e / (1 + e);
  double z1 = std::exp(-0.4) + std::exp(-0.2) + 1;
  double a11 = std::exp(-0.2) / z1, a12 = 1 / z1;
  double a21 = 1 / (1 + e), a22 = e / (1 + e);
  // rows of Σ_j α_ij x_j
  double out[4][2] = {{a01 * 1, a01 * -2},
                      {a11 * 1 + a12 * 2, a11 * -2 + a12 * 1},
                      {a21 * 1 + a22 * 2, a21 * -2 + a22 * 1},
                      {-1, 3}};
  // Head 1 (a_src = a_dst = 0): all logits 0, α uniform over N(i), out = the mean of N(i).
  double uniform[4][2] = {{0.5, -1}, {1, -1.0 / 3}, {1.5, -0.5}, {-1, 3}};
};

}  // namespace

TEST_CASE_TEMPLATE("GraphAttention on a hand-computed 4-node graph (one head)", Agg, DenseAggregation,
                   SparseAggregation) {
  auto batch = four_node_batch();
  // W = I (2 x 2), a_src = (1, 0), a_dst = (0, 1), b = (0.5, -0.5).
  const std::vector<double> p = {1, 0, 0, 1, 1, 0, 0, 1, 0.5, -0.5};
  GraphAttentionLayer<2, 2, 1, Identity, Concat, WithBias, Agg, double, Trainable> gat(4);
  REQUIRE(p.size() == gat.parameter_count);
  const double* y = gat.forward(p.data(), batch.features_data(), 4, batch.adjacency());
  const HandAttention hand;
  for (int i = 0; i < 4; ++i) {
    CHECK(y[2 * i] == doctest::Approx(hand.out[i][0] + 0.5).epsilon(1e-14));
    CHECK(y[2 * i + 1] == doctest::Approx(hand.out[i][1] - 0.5).epsilon(1e-14));
  }
}

TEST_CASE_TEMPLATE("GraphAttention with two hand-computed heads, concatenated and averaged", Agg,
                   DenseAggregation, SparseAggregation) {
  auto batch = four_node_batch();
  // W = [I | I] (2 x 4): both heads see X' = X. Head 0 attends as above, head 1 uniformly.
  const std::vector<double> w = {1, 0, 1, 0, 0, 1, 0, 1};
  const std::vector<double> att = {1, 0, 0, 0, /* a_dst */ 0, 1, 0, 0};
  const HandAttention hand;

  std::vector<double> pc = w;
  pc.insert(pc.end(), att.begin(), att.end());
  GraphAttentionLayer<2, 4, 2, Identity, Concat, NoBias, Agg, double, Trainable> concat(4);
  REQUIRE(pc.size() == concat.parameter_count);
  const double* yc = concat.forward(pc.data(), batch.features_data(), 4, batch.adjacency());
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 2; ++c) {
      CHECK(yc[4 * i + c] == doctest::Approx(hand.out[i][c]).epsilon(1e-14));
      CHECK(yc[4 * i + 2 + c] == doctest::Approx(hand.uniform[i][c]).epsilon(1e-14));
    }

  // Mean: each head has C = Out = 2 columns, the output is their average plus b = (1, 2), ReLU.
  std::vector<double> pm = pc;
  pm.push_back(1);
  pm.push_back(2);
  GraphAttentionLayer<2, 2, 2, ReLU, Mean, WithBias, Agg, double, Trainable> mean(4);
  REQUIRE(pm.size() == mean.parameter_count);
  const double* ym = mean.forward(pm.data(), batch.features_data(), 4, batch.adjacency());
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 2; ++c) {
      const double z = (hand.out[i][c] + hand.uniform[i][c]) / 2 + (c == 0 ? 1 : 2);
      CHECK(ym[2 * i + c] == doctest::Approx(z > 0 ? z : 0).epsilon(1e-14));
    }
}

namespace {

template <class Layer>
void check_empty_slots_are_zero(const grl::AdjacencyView<double>& adj, int rows, const std::vector<int>& empty) {
  Layer gat(rows);
  std::vector<double> p(Layer::parameter_count);
  grl::Rng rng(3);
  Layer::init_parameters(p.data(), rng);
  for (std::size_t k = Layer::offset_bias; k < p.size(); ++k) p[k] = 0.25;  // a bias that would show
  // Every row of x non-zero, as the encoder's output is on empty slots in GraphQNetwork.
  const auto x = grl_test::random_vector(static_cast<std::size_t>(rows) * Layer::input_width, 4, 0.5, 1.5);
  const double* y = gat.forward(p.data(), x.data(), rows, adj);
  constexpr int Out = Layer::output_width;
  for (int k = 0; k < rows * Out; ++k) REQUIRE(std::isfinite(y[k]));
  for (int i : empty)
    for (int c = 0; c < Out; ++c) CHECK(y[i * Out + c] == 0.0);
  std::vector<double> g(p.size());
  const auto dy = grl_test::random_vector(static_cast<std::size_t>(rows) * Out, 5);
  const double* dx = gat.backward(p.data(), g.data(), dy.data());
  for (double v : g) REQUIRE(std::isfinite(v));
  for (int k = 0; k < rows * Layer::input_width; ++k) REQUIRE(std::isfinite(dx[k]));
  // An empty slot is nobody's neighbour and its own row is zero: its input gets no gradient.
  for (int i : empty)
    for (int c = 0; c < Layer::input_width; ++c) CHECK(dx[i * Layer::input_width + c] == 0.0);
}

}  // namespace

TEST_CASE_TEMPLATE("GraphAttention gives empty slots exact zero rows, no NaN, no gradient", Agg, DenseAggregation,
                   SparseAggregation) {
  // Slots 1 and 4 empty (no self-loop, no edges); slot 3 present and alone (self-loop only).
  grl::GraphObservation<5, 3, double> obs;
  for (int i : {0, 2, 3}) obs.adjacency(i, i) = 1;
  obs.adjacency(0, 2) = obs.adjacency(2, 0) = 1;
  grl::GraphBatch<5, 3, double> batch(2, grl::AdjacencyForms::both);
  batch.set_graph(0, obs);
  batch.set_graph(1, grl::GraphObservation<5, 3, double>{});  // a graph with no node at all
  const std::vector<int> empty = {1, 4, 5, 6, 7, 8, 9};
  check_empty_slots_are_zero<GraphAttentionLayer<3, 4, 2, Identity, Concat, WithBias, Agg, double, Trainable>>(
      batch.adjacency(), 10, empty);
  check_empty_slots_are_zero<GraphAttentionLayer<3, 4, 3, ReLU, Mean, WithBias, Agg, double, Trainable>>(
      batch.adjacency(), 10, empty);
  // Float too: the -inf of the masked logits must not leak through exp into a NaN.
  grl::GraphBatch<5, 3, float> fb(1, grl::AdjacencyForms::both);
  grl::GraphObservation<5, 3, float> fobs;
  fobs.adjacency = obs.adjacency;
  fb.set_graph(0, fobs);
  GraphAttentionLayer<3, 4, 2, Identity, Concat, WithBias, Agg, float, Trainable> gat(5);
  std::vector<float> p(gat.parameter_count, 0.5f), x(15, 1.0f);
  const float* y = gat.forward(p.data(), x.data(), 5, fb.adjacency());
  for (int k = 0; k < 20; ++k) CHECK(std::isfinite(y[k]));
  for (int c = 0; c < 4; ++c) CHECK((y[4 + c] == 0.0f && y[16 + c] == 0.0f));
  CHECK(y[0] != 0.0f);
}

namespace {

template <int N, class Combine, int Heads>
void dense_and_csr_agree(double density, std::uint64_t seed) {
  constexpr int F = 6, Out = 8;
  grl::Rng rng(seed);
  grl::GraphBatch<N, F, double> batch(3, grl::AdjacencyForms::both);
  for (int b = 0; b < 3; ++b) batch.set_graph(b, grl_test::random_observation<N, F, double>(rng, density));
  using D = GraphAttentionLayer<F, Out, Heads, ReLU, Combine, WithBias, DenseAggregation, double, Trainable>;
  using S = GraphAttentionLayer<F, Out, Heads, ReLU, Combine, WithBias, SparseAggregation, double, Trainable>;
  D dense(batch.rows());
  S sparse(batch.rows());
  std::vector<double> p(D::parameter_count);
  D::init_parameters(p.data(), rng);
  for (std::size_t k = D::offset_bias; k < p.size(); ++k) p[k] = rng.uniform(-0.5, 0.5);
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
  CHECK(worst < 1e-12);  // the same sums in a different order
  CHECK(grl_test::any_nonzero(gd));
}

}  // namespace

TEST_CASE("GraphAttention: dense and CSR agree on random graphs of several sizes and densities") {
  for (double density : {0.0, 0.05, 0.3, 1.0}) {
    dense_and_csr_agree<1, Concat, 1>(density, 1);
    dense_and_csr_agree<5, Concat, 2>(density, 2);
    dense_and_csr_agree<40, Mean, 3>(density, 3);
    dense_and_csr_agree<67, Concat, 4>(density, 4);
  }
}

TEST_CASE("GraphAttention rejects rows that do not match the graphs, or a missing form") {
  grl::GraphBatch<4, 2, double> batch(2, grl::AdjacencyForms::both);
  GraphAttentionLayer<2, 2, 1, ReLU, Concat, NoBias, SparseAggregation, double, Trainable> gat(8);
  std::vector<double> p(gat.parameter_count), x(16);
  CHECK_THROWS_WITH_AS(gat.forward(p.data(), x.data(), 5, batch.adjacency()), doctest::Contains("rows = 5"),
                       std::invalid_argument);
  const std::vector<double> dense(16, 0.0);
  CHECK_THROWS_WITH_AS(gat.forward(p.data(), x.data(), 4, grl::AdjacencyView<double>::from_dense(4, dense.data())),
                       doctest::Contains("no CSR form"), std::invalid_argument);
  CHECK(gat.describe() == "GraphAttention 2x2 heads 1 concat nobias relu csr");
}
