// Acting and updating with the Q-network allocate nothing in steady state (counting
// operator new and Eigen's EIGEN_RUNTIME_NO_MALLOC guard).

#include "alloc_counter.hpp"
#include "../nn/graph_fixtures.hpp"

#include <grl/nn/graph_attention.hpp>
#include <grl/nn/optimizer.hpp>
#include <grl/nn/parameters.hpp>
#include <grl/rl/q_network.hpp>

#include <doctest/doctest.h>

#include <vector>

using namespace grl;

namespace {
// The graph block replaced by graph attention (dense), as in example 09.
struct Gat : ReferenceArchitecture {
  using graph_conv = GraphAttention<32, 4, ReLU, Mean>;
};
}  // namespace

TEST_CASE_TEMPLATE("Q-network forward, backward, twin and Adam allocate nothing", Net,
                   GraphQNetwork<40, 8, 3>, GraphQNetwork<40, 8, 3, float, DuelingHead<3>>,
                   GraphQNetwork<40, 8, 3, float, DuelingHead<3>, Gat>) {
  constexpr int B = 32;
  Rng rng(1);
  std::vector<GraphObservation<40, 8, float>> obs;
  for (int b = 0; b < B; ++b) obs.push_back(grl_test::random_observation<40, 8, float>(rng, 0.3));
  typename Net::batch_type batch(B), one(1);
  Net net(B, 2);
  typename Net::inference_type target(net);
  Adam<float> adam(net.parameters().size());
  typename Net::q_matrix dq = Net::q_matrix::Constant(B * 40, 3, 0.01f);

  grl_test::AllocationGuard guard;
  for (int rep = 0; rep < 2; ++rep) {
    one.set_graph(0, obs[rep]);
    net.forward(one);  // act
    for (int b = 0; b < B; ++b) batch.set_graph(b, obs[b]);
    target.forward(batch);
    net.forward(batch);
    net.backward(dq);
    adam.step(net.parameters(), net.gradients());
    soft_update<float>(target.parameters(), net.parameters(), 0.01);
  }
  CHECK(guard.stop() == 0);
}
