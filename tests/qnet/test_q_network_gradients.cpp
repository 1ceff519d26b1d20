// Finite-difference gradients of the whole graph Q-network in double, both heads, through
// the RL-filter mask, the skip concatenation and the graph convolution.

#include "../nn/finite_difference.hpp"
#include "../nn/graph_fixtures.hpp"

#include <grl/rl/q_network.hpp>

#include <doctest/doctest.h>

#include <vector>

using namespace grl;

namespace {
// A narrower network with every block present (keeps the numeric gradient fast), and the
// reference one.
struct Small : ReferenceArchitecture {
  using encoder = Layers<Dense<6>, Dense<5>>;
  using graph_conv = GraphConv<4, ReLU, WithBias, SparseAggregation>;
  using graph_fc = Layers<Dense<7>>;
  using policy = Layers<Dense<6>, Dense<5>>;
};

template <class Net>
void check_q_network_gradients(double density, std::uint64_t seed) {
  constexpr int N = Net::num_nodes, F = Net::num_features, A = Net::num_actions;
  constexpr int B = 2;
  Rng rng(seed);
  auto batch = Net::make_batch(B);  // Small aggregates through CSR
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

TEST_CASE_TEMPLATE("Q-network gradients match finite differences (small widths)", Net,
                   GraphQNetwork<7, 4, 3, double, PlainHead<3>, Small>,
                   GraphQNetwork<7, 4, 3, double, DuelingHead<3>, Small>,
                   GraphQNetwork<7, 4, 2, double, DuelingHead<2>, Small>) {
  check_q_network_gradients<Net>(0.4, 11);
  check_q_network_gradients<Net>(1.0, 12);
}

TEST_CASE_TEMPLATE("Q-network gradients match finite differences (reference network)", Net,
                   GraphQNetwork<12, 8, 3, double>, GraphQNetwork<12, 8, 3, double, DuelingHead<3>>) {
  check_q_network_gradients<Net>(0.5, 21);
}
