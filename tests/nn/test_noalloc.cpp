// After construction, forward, backward, optimizer steps and batch filling allocate nothing
// (GraphConv, GraphAttention, GraphSage and NearestConcat networks): every operator new is counted and
// Eigen's malloc guard (EIGEN_RUNTIME_NO_MALLOC) asserts.

#include "alloc_counter.hpp"
#include "graph_fixtures.hpp"

#include <grl/graph/batch.hpp>
#include <grl/nn/nearest_concat.hpp>
#include <grl/nn/network.hpp>
#include <grl/nn/optimizer.hpp>
#include <grl/nn/parameters.hpp>

#include <doctest/doctest.h>

#include <vector>

using namespace grl;

namespace {
// Wide enough (64, 128 columns, 1280 rows) that an Eigen GEMM would use heap blocking buffers.
using Wide = Layers<Dense<64>, GraphConv<128, ReLU, WithBias>, GraphConv<32, ReLU, NoBias, SparseAggregation>,
                    Dense<128>, Dense<3, Identity>>;
}  // namespace

TEST_CASE("forward, backward and Adam allocate nothing after construction") {
  constexpr int N = 40, F = 8, B = 32;
  Rng rng(1);
  GraphBatch<N, F, float> batch(B, AdjacencyForms::both);
  std::vector<GraphObservation<N, F, float>> obs;
  for (int b = 0; b < B; ++b) obs.push_back(grl_test::random_observation<N, F, float>(rng, 0.3));
  Network<F, Wide> net(B * N, 2);
  InferenceNetwork<F, Wide> target(net);
  Adam<float> adam(net.parameters().size());
  Sgd<float> sgd(net.parameters().size(), 1e-3);
  std::vector<float> dy(static_cast<std::size_t>(B) * N * 3, 0.01f);

  grl_test::AllocationGuard guard;
  for (int rep = 0; rep < 2; ++rep) {
    batch.resize(B);
    for (int b = 0; b < B; ++b) batch.set_graph(b, obs[b]);
    net.forward(batch.features_data(), batch.rows(), batch.adjacency());
    net.backward(dy.data());
    adam.step(net.parameters(), net.gradients());
    sgd.step(net.parameters(), net.gradients());
    soft_update<float>(target.parameters(), net.parameters(), 0.01);
    copy_parameters<float>(target.parameters(), net.parameters());
    target.forward(batch.features_data(), batch.rows(), batch.adjacency());
    batch.resize(1);
    net.forward(batch.features_data(), batch.rows(), batch.adjacency());
  }
  CHECK(guard.stop() == 0);
}

namespace {
// Every form of the pattern-reading graph layers: attention with Mean and Concat heads, dense
// and CSR; GraphSage with mean and sum, root weight or not, L2 normalised.
using Attention = Layers<Dense<32>, GraphAttention<32, 4, ReLU, Mean>,
                         GraphAttention<32, 4, ReLU, Concat, WithBias, SparseAggregation>,
                         GraphSage<32>, GraphSage<16, Sum, ReLU, NoBias, SparseAggregation, NoRootWeight, L2Normalize>,
                         Dense<3, Identity>>;
// The k-nearest concatenation (the merge's no-graph baseline) in front of an MLP.
using Nearest = Layers<NearestConcat<8, 4, 1>, Dense<32>, Dense<3, Identity>>;
}  // namespace

TEST_CASE_TEMPLATE("GraphAttention, GraphSage and NearestConcat forward and backward allocate nothing after construction",
                   List, Attention, Nearest) {
  constexpr int N = 40, F = 8, B = 32;
  Rng rng(3);
  GraphBatch<N, F, float> batch(B, AdjacencyForms::both);
  std::vector<GraphObservation<N, F, float>> obs;
  for (int b = 0; b < B; ++b) obs.push_back(grl_test::random_observation<N, F, float>(rng, 0.3));
  Network<F, List> net(B * N, 4);
  InferenceNetwork<F, List> target(net);
  std::vector<float> dy(static_cast<std::size_t>(B) * N * 3, 0.01f);

  grl_test::AllocationGuard guard;
  for (int rep = 0; rep < 2; ++rep) {
    batch.resize(B);
    for (int b = 0; b < B; ++b) batch.set_graph(b, obs[b]);
    net.forward(batch.features_data(), batch.rows(), batch.adjacency());
    net.backward(dy.data());
    target.forward(batch.features_data(), batch.rows(), batch.adjacency());
    batch.resize(1);
    net.forward(batch.features_data(), batch.rows(), batch.adjacency());
    net.backward(dy.data());
  }
  CHECK(guard.stop() == 0);
}

TEST_CASE("the allocation counter sees allocations (the tests above can fail)") {
  grl_test::AllocationGuard guard;
  // A direct call (not a new-expression, which the compiler may elide), kept alive by volatile.
  void* volatile p = ::operator new(16);
  const std::size_t n = guard.stop();
  ::operator delete(p);
  CHECK(n == 1);
}
