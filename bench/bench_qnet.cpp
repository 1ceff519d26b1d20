// The reference graph Q-network (docs/architecture.md) on ramp-like 40-node graphs: act (forward of one
// graph), forward+backward on a batch of 32, and the network part of a Double-DQN update
// (online Q(s), online and target Q(s'), backward, Adam). Counters: flops as a rate.
//
//   grl-bench --benchmark_filter='BM_QNet' --benchmark_min_time=0.05

#include "fixtures.hpp"

#include <grl/nn/optimizer.hpp>
#include <grl/rl/q_network.hpp>

#include <benchmark/benchmark.h>

#include <string>
#include <type_traits>
#include <vector>

namespace {

constexpr int N = grl_bench::ramp_slots, F = grl_bench::ramp_features, A = 3, B = 32;
constexpr int kHumans = grl_bench::ramp_humans;
using grl_bench::ramp_scene_random_links;

template <class Net>
typename Net::batch_type make_batch(int graphs, std::uint64_t seed) {
  grl::Rng rng(seed);
  auto batch = Net::make_batch(graphs);
  for (int b = 0; b < graphs; ++b) batch.set_graph(b, ramp_scene_random_links(rng));
  return batch;
}

// FLOPs of one forward of one graph, as executed: encoder, graph-conv weights and the dense
// aggregation on all N rows; graph FC, policy and head on the agent rows only (the network
// skips the others, whose Q is 0).
template <class Net>
constexpr double forward_flops_per_graph() {
  constexpr double head = std::is_same_v<typename Net::head_type, grl::DuelingHead<A>> ? 32 * (A + 1) : 32 * A;
  constexpr double all_rows = 2.0 * (8 * 32 + 32 * 32 + 32 * 32) + 2.0 * N * 32;
  constexpr double agent_rows = 2.0 * (32 * 32 + 64 * 32 + 32 * 32 + head);
  return N * all_rows + (N - kHumans) * agent_rows;
}

template <class Net>
void qnet_forward(benchmark::State& state) {
  auto batch = make_batch<Net>(1, 1);
  Net net(1, 2);
  for (auto _ : state) {
    benchmark::DoNotOptimize(net.forward(batch).data());
    benchmark::ClobberMemory();
  }
  grl_bench::set_rate(state, "flops", forward_flops_per_graph<Net>());
}

template <class Net>
void qnet_forward_backward(benchmark::State& state) {
  auto batch = make_batch<Net>(B, 1);
  Net net(B, 2);
  typename Net::q_matrix dq = Net::q_matrix::Constant(B * N, A, 0.01f);
  for (auto _ : state) {
    net.forward(batch);
    net.backward(dq);
    benchmark::DoNotOptimize(net.gradients().data());
    benchmark::ClobberMemory();
  }
  // Backward costs about twice the forward (weight and input gradients), less the first
  // layer's input gradient.
  grl_bench::set_rate(state, "flops", B * 3 * forward_flops_per_graph<Net>());
}

// The network work of one Double-DQN update on a batch of 32: Q(s) online, Q(s') online
// (argmax) and target (value), backward, Adam step. Targets and loss are the agent's (rl).
template <class Net>
void qnet_double_dqn_update(benchmark::State& state) {
  auto s = make_batch<Net>(B, 1);
  auto s_next = make_batch<Net>(B, 3);
  Net online(B, 2);
  typename Net::inference_type target(online);
  grl::Adam<float> adam(online.parameters().size());
  typename Net::q_matrix dq = Net::q_matrix::Constant(B * N, A, 0.01f);
  for (auto _ : state) {
    benchmark::DoNotOptimize(online.forward(s_next).data());
    benchmark::DoNotOptimize(target.forward(s_next).data());
    online.forward(s);
    online.backward(dq);
    adam.step(online.parameters(), online.gradients());
    benchmark::ClobberMemory();
  }
  grl_bench::set_rate(state, "flops", B * 5 * forward_flops_per_graph<Net>());
}

// Filling one batch slot from an observation: copy features and mask, normalise Â (dense
// and CSR). An update fills 2 x 32 of these (s and s').
void graph_batch_set_graph(benchmark::State& state, grl::AdjacencyForms forms) {
  grl::Rng rng(1);
  const auto obs = ramp_scene_random_links(rng);
  grl::GraphBatch<N, F, float> batch(B, forms);
  int slot = 0;
  for (auto _ : state) {
    batch.set_graph(slot, obs);
    slot = (slot + 1) % B;
    benchmark::ClobberMemory();
  }
}
BENCHMARK_CAPTURE(graph_batch_set_graph, dense, grl::AdjacencyForms::dense)->Name("BM_GraphBatch_SetGraph/40/dense");
BENCHMARK_CAPTURE(graph_batch_set_graph, both, grl::AdjacencyForms::both)->Name("BM_GraphBatch_SetGraph/40/both");

using Plain = grl::GraphQNetwork<N, F, A>;
using Dueling = grl::GraphQNetwork<N, F, A, float, grl::DuelingHead<A>>;

BENCHMARK_TEMPLATE(qnet_forward, Plain)->Name("BM_QNetForward/plain");
BENCHMARK_TEMPLATE(qnet_forward, Dueling)->Name("BM_QNetForward/dueling");
BENCHMARK_TEMPLATE(qnet_forward_backward, Plain)->Name("BM_QNetForwardBackward/plain");
BENCHMARK_TEMPLATE(qnet_forward_backward, Dueling)->Name("BM_QNetForwardBackward/dueling");
BENCHMARK_TEMPLATE(qnet_double_dqn_update, Plain)->Name("BM_QNetDoubleDQNUpdate/plain");
BENCHMARK_TEMPLATE(qnet_double_dqn_update, Dueling)->Name("BM_QNetDoubleDQNUpdate/dueling");

}  // namespace
