// GraphAttention and GraphSage as an architecture's graph_conv block: the whole Q-network's
// finite-difference gradients (double, both heads, dense and CSR forms), the batch form the
// network asks for, and the layer named in the shape signature.

#include "../nn/finite_difference.hpp"
#include "../nn/graph_fixtures.hpp"

#include <grl/nn/graph_attention.hpp>
#include <grl/nn/graph_sage.hpp>
#include <grl/rl/q_network.hpp>

#include <doctest/doctest.h>

#include <string>
#include <vector>

using namespace grl;

namespace {
// Narrow blocks keep the numeric gradient fast; every block is present.
struct SmallGat : ReferenceArchitecture {
  using encoder = Layers<Dense<6>, Dense<5>>;
  using graph_conv = GraphAttention<4, 2, ReLU, Concat>;
  using graph_fc = Layers<Dense<7>>;
  using policy = Layers<Dense<6>, Dense<5>>;
};
struct SmallGatCsr : SmallGat {
  using graph_conv = GraphAttention<4, 3, ReLU, Mean, WithBias, SparseAggregation>;
};
struct SmallSage : SmallGat {
  using graph_conv = GraphSage<4>;
};
struct SmallSageCsr : SmallGat {
  using graph_conv = GraphSage<4, Mean, ReLU, WithBias, SparseAggregation, RootWeight, L2Normalize>;
};

template <class Net>
void check_q_network_gradients(double density, std::uint64_t seed) {
  constexpr int N = Net::num_nodes, F = Net::num_features, A = Net::num_actions;
  constexpr int B = 2;
  Rng rng(seed);
  auto batch = Net::make_batch(B);
  for (int b = 0; b < B; ++b) batch.set_graph(b, grl_test::random_observation<N, F, double>(rng, density));
  Net net(B, seed + 1);
  typename Net::q_matrix r(B * N, A);
  for (int i = 0; i < r.size(); ++i) r.data()[i] = rng.uniform(-1, 1);
  auto loss = [&] { return (net.forward(batch).array() * r.array()).sum(); };
  loss();
  net.backward(r);
  const std::vector<double> g(net.gradients().begin(), net.gradients().end());
  const auto numeric = grl_test::numeric_gradient(net.parameters(), loss);
  grl_test::check_gradient(g, numeric);
}
}  // namespace

TEST_CASE_TEMPLATE("Q-network gradients with a GraphAttention or GraphSage block match finite differences", Net,
                   GraphQNetwork<7, 4, 3, double, PlainHead<3>, SmallGat>,
                   GraphQNetwork<7, 4, 3, double, DuelingHead<3>, SmallGatCsr>,
                   GraphQNetwork<7, 4, 3, double, DuelingHead<3>, SmallSage>,
                   GraphQNetwork<7, 4, 3, double, PlainHead<3>, SmallSageCsr>) {
  check_q_network_gradients<Net>(0.4, 11);
  check_q_network_gradients<Net>(1.0, 12);
}

TEST_CASE("the Q-network asks for the adjacency form its attention block reads and names it") {
  using Dense = GraphQNetwork<7, 4, 3, float, PlainHead<3>, SmallGat>;
  using Csr = GraphQNetwork<7, 4, 3, float, PlainHead<3>, SmallGatCsr>;
  CHECK(Dense::adjacency_forms == AdjacencyForms::dense);
  CHECK(Csr::adjacency_forms == AdjacencyForms::csr);
  const Csr net(1, 3);
  CHECK(net.shape_signature().find("|GraphAttention 5x4 heads 3 mean bias relu csr|") != std::string::npos);
}
