#pragma once
// What the benchmark suites share: rate counters; the random graphs and the timing loop of the
// single-layer benchmarks (bench_gcn.cpp, bench_gat.cpp); the two kinds of ramp-like 40-node
// scenes (bench_qnet.cpp builds one, bench_agent.cpp and bench_gat.cpp the other); and the
// agent settings and act / update loops (bench_agent.cpp, bench_gat.cpp). All suites link
// into one grl-bench, so everything here is inline and generated data is cached once.

#include <grl/graph/adjacency.hpp>
#include <grl/graph/csr.hpp>
#include <grl/graph/gcn_norm.hpp>
#include <grl/graph/observation.hpp>
#include <grl/core/rng.hpp>
#include <grl/rl/agents.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace grl_bench {

using Scalar = float;

// ---- counters ---------------------------------------------------------------------------

/// Counter `name` as a rate: `per_iteration` units per iteration, per second.
inline void set_rate(benchmark::State& state, const char* name, double per_iteration) {
  state.counters[name] =
      benchmark::Counter(per_iteration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// The layer benchmarks' two rates: flops (2 per multiply-add) and bytes (their traffic model).
inline void set_rates(benchmark::State& state, double flops, double bytes) {
  set_rate(state, "flops", flops);
  set_rate(state, "bytes", bytes);
}

// ---- random graphs for single layers --------------------------------------------------

/// Entries per row of random_graph, the self-loop included.
inline constexpr double average_degree = 8;

/// A random undirected graph of n nodes with self-loops and about average_degree entries per
/// row, as a CSR pattern (values 1: what attention and SAGE read). Seeded by n, generated once
/// per size and kept (the benchmarks are registered once per width).
inline const grl::CsrMatrix<Scalar>& random_graph(int n) {
  static std::vector<std::pair<int, grl::CsrMatrix<Scalar>>> cache;
  for (auto& [size, m] : cache)
    if (size == n) return m;
  grl::Rng rng(static_cast<std::uint64_t>(n));
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(n));
  const double p_edge = n > 1 ? std::min(1.0, (average_degree - 1) / (n - 1)) : 0.0;
  if (n <= 2048) {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (rng.uniform01() < p_edge) {
          adj[i].push_back(j);
          adj[j].push_back(i);
        }
  } else {  // sparse sampling: (degree - 1) / 2 random partners per node
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < static_cast<int>((average_degree - 1) / 2); ++k) {
        const int j = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
        if (j == i) continue;
        adj[i].push_back(j);
        adj[j].push_back(i);
      }
  }
  std::vector<int> rows, cols;
  std::vector<Scalar> ones;
  for (int i = 0; i < n; ++i) {
    adj[i].push_back(i);
    std::sort(adj[i].begin(), adj[i].end());
    adj[i].erase(std::unique(adj[i].begin(), adj[i].end()), adj[i].end());
    for (int j : adj[i]) {
      rows.push_back(i);
      cols.push_back(j);
      ones.push_back(1);
    }
  }
  cache.emplace_back(n, grl::CsrMatrix<Scalar>::from_sorted_triplets(n, rows, cols, ones));
  return cache.back().second;
}

/// random_graph(n) with the values of Â = D^-1/2 A D^-1/2 (what GraphConv reads), kept too.
inline const grl::CsrMatrix<Scalar>& normalised_random_graph(int n) {
  static std::vector<std::pair<int, grl::CsrMatrix<Scalar>>> cache;
  for (auto& [size, m] : cache)
    if (size == n) return m;
  cache.emplace_back(n, grl::gcn_norm(random_graph(n)));
  return cache.back().second;
}

/// The dense column-major n x n block of a CSR matrix.
inline std::vector<Scalar> dense_of(const grl::CsrMatrix<Scalar>& m) {
  const int n = m.rows();
  std::vector<Scalar> d(static_cast<std::size_t>(n) * n, 0);
  for (int i = 0; i < n; ++i)
    for (int k = m.row_ptr()[i]; k < m.row_ptr()[i + 1]; ++k) d[m.col()[k] * n + i] = m.values()[k];
  return d;
}

/// n values uniform in [-1, 1) from `seed`.
inline std::vector<Scalar> random_values(std::size_t n, std::uint64_t seed) {
  grl::Rng rng(seed);
  std::vector<Scalar> v(n);
  for (auto& x : v) x = static_cast<Scalar>(rng.uniform(-1, 1));
  return v;
}

/// Times one graph layer on `graph` (n nodes), in the form the layer reads (the dense
/// column-major block, or CSR): its forward, or, after one forward, its backward with input
/// gradient. Parameters from init_parameters with Rng(1), inputs random_values(seed 2),
/// output gradients random_values(seed 3). The caller sets the counters.
template <class Layer>
void time_graph_layer(benchmark::State& state, const grl::CsrMatrix<Scalar>& graph, bool backward) {
  const int n = graph.rows();
  const std::vector<Scalar> dense = Layer::sparse ? std::vector<Scalar>{} : dense_of(graph);
  const auto adj = Layer::sparse ? grl::AdjacencyView<Scalar>::from_csr(graph)
                                 : grl::AdjacencyView<Scalar>::from_dense(n, dense.data());
  Layer layer(n);
  std::vector<Scalar> p(Layer::parameter_count), g(Layer::parameter_count);
  grl::Rng rng(1);
  Layer::init_parameters(p.data(), rng);
  const auto x = random_values(static_cast<std::size_t>(n) * Layer::input_width, 2);
  const auto dy = random_values(static_cast<std::size_t>(n) * Layer::output_width, 3);
  layer.forward(p.data(), x.data(), n, adj);
  for (auto _ : state) {
    if (backward)
      benchmark::DoNotOptimize(layer.backward(p.data(), g.data(), dy.data(), true));
    else
      benchmark::DoNotOptimize(layer.forward(p.data(), x.data(), n, adj));
    benchmark::ClobberMemory();
  }
}

// ---- ramp-like scenes ---------------------------------------------------------------------

/// The ramp scenario's graph: 40 slots, HVs in slots 0..19, AVs in 20..39, 8 features.
inline constexpr int ramp_slots = 40, ramp_humans = 20, ramp_features = 8;
using RampObservation = grl::GraphObservation<ramp_slots, ramp_features, Scalar>;

/// All 40 vehicles present with uniform random features in every column; every AV–AV pair
/// linked, each AV–HV pair with probability 0.25, no HV–HV links; self-loops; the mask selects
/// the AVs.
inline RampObservation ramp_scene_random_links(grl::Rng& rng) {
  constexpr int N = ramp_slots, F = ramp_features;
  RampObservation obs;
  for (int i = 0; i < N; ++i) {
    obs.adjacency(i, i) = 1;
    obs.mask[i] = i >= ramp_humans ? 1 : 0;
    for (int f = 0; f < F; ++f) obs.features(i, f) = static_cast<Scalar>(rng.uniform01());
  }
  for (int i = ramp_humans; i < N; ++i)
    for (int j = 0; j < i; ++j)
      if (j >= ramp_humans || rng.uniform01() < 0.25) obs.adjacency(i, j) = obs.adjacency(j, i) = 1;
  return obs;
}

/// All 40 vehicles present with the environment's kind of features (speed, position x,
/// lane one-hot, and the intention one-hot of AVs); every AV–AV pair linked, AV–HV pairs
/// within a sensing window of 0.04 in x (20 m of a 500 m road); self-loops; the mask selects
/// the AVs.
inline RampObservation ramp_scene_sensing_window(grl::Rng& rng) {
  constexpr int N = ramp_slots;
  RampObservation o;
  std::array<double, N> x{};
  for (int n = 0; n < N; ++n) {
    x[n] = rng.uniform01();
    o.features(n, 0) = static_cast<Scalar>(rng.uniform01());
    o.features(n, 1) = static_cast<Scalar>(x[n]);
    o.features(n, 2 + static_cast<int>(rng.below(3))) = 1.0f;
    if (n >= ramp_humans) o.features(n, 5 + static_cast<int>(rng.below(3))) = 1.0f;
    o.adjacency(n, n) = 1;
    o.mask(n) = n >= ramp_humans ? 1 : 0;
  }
  for (int i = ramp_humans; i < N; ++i)
    for (int j = 0; j < N; ++j)
      if ((j >= ramp_humans || std::abs(x[i] - x[j]) < 0.04) && i != j) o.adjacency(i, j) = o.adjacency(j, i) = 1;
  return o;
}

/// `count` scenes of ramp_scene_sensing_window from one generator seeded with `seed`.
inline std::vector<RampObservation> sensing_window_scenes(int count, std::uint64_t seed) {
  grl::Rng rng(seed);
  std::vector<RampObservation> out;
  for (int i = 0; i < count; ++i) out.push_back(ramp_scene_sensing_window(rng));
  return out;
}

// ---- agents -----------------------------------------------------------------------------

/// Agent settings of the act / update benchmarks: replay of 4096, no random phase, and a
/// replay_start_size that observe() never reaches, so only the benchmark calls update().
inline grl::AgentParameters agent_parameters() {
  grl::AgentParameters p;
  p.replay_capacity = 4096;
  p.replay_start_size = 1'000'000'000;
  p.random_steps = 0;
  p.exploration = grl::ExplorationMode::joint;
  return p;
}

/// Times Agent::act on 16 sensing-window scenes in turn; counter flops (per act) as a rate.
template <class Agent>
void time_act(benchmark::State& state, double flops_per_act) {
  Agent agent(agent_parameters());
  const auto obs = sensing_window_scenes(16, 1);
  std::size_t i = 0;
  for (auto _ : state) {
    auto a = agent.act(obs[i++ & 15]);
    benchmark::DoNotOptimize(a);
  }
  state.counters["flops"] = benchmark::Counter(flops_per_act, benchmark::Counter::kIsIterationInvariantRate);
}

/// Times one update (batch 32) and soft target sync (tau 0.01) after 2048 observed
/// transitions of 64 sensing-window scenes (episodes of 200 steps); counter flops (per
/// update) as a rate.
template <class Agent>
void time_update(benchmark::State& state, double flops_per_update) {
  auto p = agent_parameters();
  p.target_update_tau = 0.01;
  Agent agent(p);
  const auto obs = sensing_window_scenes(64, 2);
  const grl::ActionVector<ramp_slots> a = grl::ActionVector<ramp_slots>::Ones();
  for (int t = 0; t < 2048; ++t)
    agent.observe(obs[t & 63], a, 1.0, obs[(t + 1) & 63], grl::StepResult{1.0, t % 200 == 199, false});
  for (auto _ : state) {
    benchmark::DoNotOptimize(agent.update());
    agent.sync_target();
  }
  state.counters["flops"] = benchmark::Counter(flops_per_update, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace grl_bench
