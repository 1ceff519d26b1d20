// The graph Q-network: reference shapes, masking of outputs and gradients, the dueling
// aggregation, per-graph independence within a batch, the forward-only twin, custom
// architectures and heads.

#include "../nn/graph_fixtures.hpp"

#include <grl/rl/q_network.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace grl;

namespace {
constexpr int N = 40, F = 8, A = 3;
using Plain = GraphQNetwork<N, F, A>;
using Dueling = GraphQNetwork<N, F, A, float, DuelingHead<A>>;

template <class Net>
typename Net::batch_type random_batch(int graphs, std::uint64_t seed) {
  Rng rng(seed);
  typename Net::batch_type batch(graphs);
  for (int b = 0; b < graphs; ++b)
    batch.set_graph(b, grl_test::random_observation<Net::num_nodes, Net::num_features,
                                                typename Net::scalar_type>(rng, 0.3));
  return batch;
}
}  // namespace

TEST_CASE("the reference network has the paper's shapes") {
  // Encoder 8*32+32 + 32*32+32; GCN 32*32 (no bias); FC 32*32+32; policy 64*32+32 + 32*32+32.
  constexpr std::size_t body = 288 + 1056 + 1024 + 1056 + 2080 + 1056;
  CHECK(Plain::parameter_count == body + 32 * 3 + 3);
  CHECK(Dueling::parameter_count == body + 32 * 4 + 4);
  Plain net(1, 0);
  CHECK(net.parameters().size() == Plain::parameter_count);
  CHECK(net.shape_signature() ==
        "GraphQNetwork<N=40,F=8,A=3>[Dense 8x32 bias relu|Dense 32x32 bias relu|"
        "GraphConv 32x32 nobias relu dense|Dense 32x32 bias relu|Concat 64|"
        "Dense 64x32 bias relu|Dense 32x32 bias relu|Dense 32x3 bias identity]");
  Dueling dn(1, 0);
  CHECK(dn.shape_signature().ends_with("|DuelingHead 32x(1+3)]"));
  CHECK(Plain::num_nodes == 40);
  CHECK(Plain::num_features == 8);
  CHECK(Plain::num_actions == 3);
}

TEST_CASE_TEMPLATE("rows of masked slots are 0 and get no gradient", Net, Plain, Dueling) {
  auto batch = random_batch<Net>(3, 4);
  Net net(3, 5);
  const auto& q = net.forward(batch);
  REQUIRE(q.rows() == 3 * N);
  int agents = 0;
  for (int i = 0; i < batch.rows(); ++i) {
    if (batch.mask(i) == 0) {
      CHECK(q.row(i).isZero());
    } else {
      ++agents;
      CHECK(!q.row(i).isZero());
    }
  }
  REQUIRE(agents > 0);
  REQUIRE(agents < batch.rows());
  // dQ on masked rows must not matter: garbage there gives the same gradients as zeros.
  typename Net::q_matrix dq = Net::q_matrix::Zero(3 * N, A), dq_garbage(3 * N, A);
  Rng rng(6);
  for (int i = 0; i < dq.rows(); ++i)
    for (int a = 0; a < A; ++a) {
      const float v = static_cast<float>(rng.uniform(-1, 1));
      dq_garbage(i, a) = batch.mask(i) ? v : 1e3f;
      dq(i, a) = batch.mask(i) ? v : 0.f;
    }
  net.backward(dq);
  const std::vector<float> g(net.gradients().begin(), net.gradients().end());
  net.backward(dq_garbage);
  CHECK(std::equal(g.begin(), g.end(), net.gradients().begin()));
  CHECK(std::any_of(g.begin(), g.end(), [](float v) { return v != 0; }));
}

TEST_CASE("the dueling head computes Q = V + A - mean(A)") {
  using L = DuelingHeadLayer<4, 3, double, Trainable>;
  L head(2);
  // W (4 x (1+3)) row-major and b, chosen so V and A are easy: x·W picks columns of x.
  std::vector<double> p(L::parameter_count, 0.0);
  p[0 * 4 + 0] = 1;  // V = x0
  p[1 * 4 + 1] = 1;  // A1 = x1
  p[2 * 4 + 2] = 1;  // A2 = x2
  p[3 * 4 + 3] = 1;  // A3 = x3
  p[16 + 0] = 0.5;   // bias of V
  const std::vector<double> x = {1, 2, 4, 9,  //
                                 -1, 0, 0, 3};
  const double* q = head.forward(p.data(), x.data(), 2);
  // Row 0: V = 1.5, A = [2, 4, 9], mean 5 -> Q = [-1.5, 0.5, 5.5].
  CHECK(q[0] == doctest::Approx(-1.5));
  CHECK(q[1] == doctest::Approx(0.5));
  CHECK(q[2] == doctest::Approx(5.5));
  // Row 1: V = -0.5, A = [0, 0, 3], mean 1 -> Q = [-1.5, -1.5, 1.5].
  CHECK(q[3] == doctest::Approx(-1.5));
  CHECK(q[5] == doctest::Approx(1.5));
  // The advantages' mean is subtracted: Q - V has zero mean in every row.
  for (int i = 0; i < 2; ++i) {
    const double* s = head.streams_output() + i * 4;
    CHECK((q[3 * i] + q[3 * i + 1] + q[3 * i + 2]) / 3 == doctest::Approx(s[0]));
  }
}

TEST_CASE_TEMPLATE("graphs in one batch do not interact", Net, Plain, Dueling) {
  auto batch = random_batch<Net>(4, 7);
  Net net(4, 8);
  const typename Net::q_matrix all = net.forward(batch);
  for (int b = 0; b < 4; ++b) {
    typename Net::batch_type single(1);
    // Graph b again, drawn from the same generator sequence random_batch used.
    typename Net::batch_type::observation_type obs;
    Rng rng(7);
    for (int k = 0; k <= b; ++k) obs = grl_test::random_observation<N, F, float>(rng, 0.3);
    single.set_graph(0, obs);
    const auto& q = net.forward(single);
    for (int n = 0; n < N; ++n)
      for (int a = 0; a < A; ++a)
        CHECK(q(n, a) == doctest::Approx(all(b * N + n, a)).epsilon(1e-5));
  }
}

TEST_CASE_TEMPLATE("the forward-only twin gives identical Q values", Net, Plain, Dueling) {
  auto batch = random_batch<Net>(2, 9);
  Net net(2, 10);
  typename Net::inference_type twin(net);
  static_assert(!Net::inference_type::capability::trainable);
  REQUIRE(twin.parameters().size() == net.parameters().size());
  CHECK(twin.shape_signature() == net.shape_signature());
  const typename Net::q_matrix q = net.forward(batch);
  CHECK(twin.forward(batch) == q);
  // A smaller twin for acting on one graph.
  typename Net::inference_type small(net, 1);
  CHECK(small.max_batch() == 1);
  CHECK_THROWS_WITH_AS(small.forward(batch), doctest::Contains("batch of 2 graphs"), std::invalid_argument);
  // Parameters follow the source only when copied.
  net.parameters()[0] += 1.f;
  CHECK(twin.parameters()[0] != net.parameters()[0]);
  twin.copy_parameters_from(net.parameters());
  CHECK(twin.parameters()[0] == net.parameters()[0]);
}

TEST_CASE("rows past a smaller batch are zero, and backward checks its rows") {
  auto batch = random_batch<Plain>(2, 11);
  Plain net(2, 12);
  net.forward(batch);
  batch.resize(1);
  const auto& q = net.forward(batch);
  CHECK(net.rows() == N);
  CHECK(q.bottomRows(N).isZero());
  Plain::q_matrix short_dq = Plain::q_matrix::Zero(N - 1, A);
  CHECK_THROWS_WITH_AS(net.backward(short_dq), doctest::Contains("dq has 39 rows"), std::invalid_argument);
}

TEST_CASE("make_batch keeps the form the graph layer reads, a batch without it is rejected") {
  static_assert(Plain::adjacency_forms == AdjacencyForms::dense);
  Rng rng(13);
  auto batch = Plain::make_batch(1);
  const auto obs = grl_test::random_observation<N, F, float>(rng, 0.3);
  batch.set_graph(0, obs);
  Plain net(1, 14);
  const Plain::q_matrix q = net.forward(batch);
  Plain::batch_type both(1, AdjacencyForms::both);
  both.set_graph(0, obs);
  CHECK(net.forward(both) == q);
  Plain::batch_type csr_only(1, AdjacencyForms::csr);
  csr_only.set_graph(0, obs);
  CHECK_THROWS_WITH_AS(net.forward(csr_only), doctest::Contains("no dense form"), std::invalid_argument);
}

TEST_CASE("same seed, same network") {
  Plain a(1, 3), b(1, 3), c(1, 4);
  CHECK(std::equal(a.parameters().begin(), a.parameters().end(), b.parameters().begin()));
  CHECK(!std::equal(a.parameters().begin(), a.parameters().end(), c.parameters().begin()));
}

namespace {
// A user's architecture (one block overridden) and a user's head.
struct WidePolicy : ReferenceArchitecture {
  using policy = Layers<Dense<48>, Dense<16, Identity>>;
};
template <int Actions>
struct TanhFreeHead {  // a head the library does not know: a bias-free linear map
  static constexpr int num_actions = Actions;
  static constexpr int output_width = Actions;
  static constexpr int input_width = deduced_width;
  template <int In, class Scalar, Capability Cap>
  using bind = DenseLayer<In, Actions, Identity, NoBias, Scalar, Cap>;
};
}  // namespace

TEST_CASE("custom architectures and heads plug into the slots") {
  using Net = GraphQNetwork<N, F, 5, float, TanhFreeHead<5>, WidePolicy>;
  static_assert(QHead<TanhFreeHead<5>>);
  Net net(1, 1);
  CHECK(Net::parameter_count == 288 + 1056 + 1024 + 1056 + (64 * 48 + 48) + (48 * 16 + 16) + 16 * 5);
  auto batch = random_batch<Net>(1, 2);
  CHECK(net.forward(batch).cols() == 5);
  CHECK(net.shape_signature().ends_with("Dense 48x16 bias identity|Dense 16x5 nobias identity]"));
}
