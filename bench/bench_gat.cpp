// Graph attention and GraphSAGE benchmarks: one GraphAttention layer (F -> F, bias, ReLU;
// one head, and 4 heads under Concat and Mean) and one GraphSage layer (F -> F, mean, root
// weight, bias, ReLU), forward and backward, dense per-graph blocks and CSR, on the same
// random graphs as bench_gcn.cpp; and the act / update cost of a D3QN agent whose graph block
// is GraphAttention<32, 4, ReLU, Mean> (example 09's architecture). Counters: flops and bytes
// as rates, with the models stated at gat_flops / sage_flops below.
//
//   grl-bench --benchmark_filter='BM_(GAT|SAGE)' --benchmark_min_time=0.05
//   grl-bench --benchmark_filter='BM_(Act|Update)/d3qn' --benchmark_min_time=0.2

#include <grl/graph/adjacency.hpp>
#include <grl/graph/csr.hpp>
#include <grl/nn/graph_attention.hpp>
#include <grl/nn/graph_sage.hpp>
#include <grl/nn/random.hpp>
#include <grl/rl/agents.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

namespace {

using Scalar = float;
constexpr double kAverageDegree = 8;  // entries per row, self-loop included (as bench_gcn.cpp)

// bench_gcn.cpp's generator (same seeds, so the same graphs): undirected, self-loops, about
// kAverageDegree entries per row; values 1 (attention and SAGE read only the pattern).
const grl::CsrMatrix<Scalar>& random_graph(int n) {
  static std::vector<std::pair<int, grl::CsrMatrix<Scalar>>> cache;
  for (auto& [size, m] : cache)
    if (size == n) return m;
  grl::Rng rng(static_cast<std::uint64_t>(n));
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(n));
  const double p_edge = n > 1 ? std::min(1.0, (kAverageDegree - 1) / (n - 1)) : 0.0;
  if (n <= 2048) {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (rng.uniform01() < p_edge) {
          adj[i].push_back(j);
          adj[j].push_back(i);
        }
  } else {
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < static_cast<int>((kAverageDegree - 1) / 2); ++k) {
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

std::vector<Scalar> dense_of(const grl::CsrMatrix<Scalar>& m) {
  const int n = m.rows();
  std::vector<Scalar> d(static_cast<std::size_t>(n) * n, 0);
  for (int i = 0; i < n; ++i)
    for (int k = m.row_ptr()[i]; k < m.row_ptr()[i + 1]; ++k) d[m.col()[k] * n + i] = m.values()[k];
  return d;
}

std::vector<Scalar> random_values(std::size_t n, std::uint64_t seed) {
  grl::Rng rng(seed);
  std::vector<Scalar> v(n);
  for (auto& x : v) x = static_cast<Scalar>(rng.uniform(-1, 1));
  return v;
}

void set_rates(benchmark::State& state, double flops, double bytes) {
  const auto it = static_cast<double>(state.iterations());
  state.counters["flops"] = benchmark::Counter(flops * it, benchmark::Counter::kIsRate);
  state.counters["bytes"] = benchmark::Counter(bytes * it, benchmark::Counter::kIsRate);
}

// Attention entries the kernel evaluates per head: every (i, j) of a dense block, the stored
// entries of CSR. Per entry: u = t + s, LeakyReLU, - max, exp, * 1/Σ: 5 FLOP, exp counted as
// one (it is ~15 instructions: the count understates the work). Forward: X·W 2nF·HC, the two
// logit dot products 4n·HC, attention 5·entries·H, aggregation 2·entries·HC, bias 1 per output.
// Backward: the softmax recomputed, dα and dX' products (2 x 2·entries·HC), de and du 4 per
// entry and head, the logits' gradients 8n·HC, dW and dX 4nF·HC.
double gat_flops(double n, double entries, int f, int heads, int hc, int out, bool backward) {
  const double fwd = 2 * n * f * hc + 4 * n * hc + 5 * entries * heads + 2 * entries * hc + n * out;
  if (!backward) return fwd;
  return 5 * entries * heads + 4 * entries * hc + 4 * entries * heads + 8 * n * hc + 4 * n * f * hc;
}

// Compulsory traffic: the adjacency (dense 4n², CSR 8·nnz + 4(n + 1)), X, W, the attention
// vectors and Y once; backward adds dY, dW and dX.
double gat_bytes(double n, double adj_bytes, int f, int hc, int out, bool backward) {
  const double fwd = adj_bytes + 4 * (n * f + double(f) * hc + 2.0 * hc + n * out);
  return backward ? fwd + 4 * (n * out + double(f) * hc + n * f) : fwd;
}

template <int F, int Heads, class Combine, class Agg>
void gat(benchmark::State& state, int n, bool backward) {
  using Layer = grl::GraphAttentionLayer<F, F, Heads, grl::ReLU, Combine, grl::WithBias, Agg, Scalar, grl::Trainable>;
  constexpr bool sparse = Layer::sparse;
  const auto& csr = random_graph(n);
  const std::vector<Scalar> dense = sparse ? std::vector<Scalar>{} : dense_of(csr);
  const auto adj = sparse ? grl::AdjacencyView<Scalar>::from_csr(csr) : grl::AdjacencyView<Scalar>::from_dense(n, dense.data());
  Layer layer(n);
  std::vector<Scalar> p(Layer::parameter_count), g(Layer::parameter_count);
  grl::Rng rng(1);
  Layer::init_parameters(p.data(), rng);
  const auto x = random_values(static_cast<std::size_t>(n) * F, 2);
  const auto dy = random_values(static_cast<std::size_t>(n) * F, 3);
  layer.forward(p.data(), x.data(), n, adj);
  for (auto _ : state) {
    if (backward)
      benchmark::DoNotOptimize(layer.backward(p.data(), g.data(), dy.data(), true));
    else
      benchmark::DoNotOptimize(layer.forward(p.data(), x.data(), n, adj));
    benchmark::ClobberMemory();
  }
  const double nnz = csr.nonzeros();
  const double entries = sparse ? nnz : double(n) * n;
  const double adj_bytes = sparse ? nnz * 8 + (n + 1) * 4.0 : 4.0 * n * n;
  constexpr int hc = Layer::transformed_width;
  set_rates(state, gat_flops(n, entries, F, Heads, hc, F, backward), gat_bytes(n, adj_bytes, F, hc, F, backward));
  state.counters["nnz"] = nnz;
}

// GraphSage (mean, root weight, bias, ReLU), F -> F. Forward: the neighbour sums (dense: the
// 0/1 tile product, 2n²F; CSR: 1 add per entry and column, nnz·F) and the mean's scale nF,
// two weight products 4nF², bias nF. Backward: dW_neigh, dW_root (4nF²), dH and dX (4nF²),
// the scale nF and the transposed sums (as forward). Traffic as GAT's with two W.
double sage_flops(double n, double nnz, int f, bool sparse, bool backward) {
  const double agg = sparse ? nnz * f : 2.0 * n * n * f;
  const double fwd = agg + n * f + 4 * n * f * f + n * f;
  return backward ? agg + n * f + 8 * n * f * f : fwd;
}

template <int F, class Agg>
void sage(benchmark::State& state, int n, bool backward) {
  using Layer = grl::GraphSageLayer<F, F, grl::Mean, grl::ReLU, grl::WithBias, Agg, grl::RootWeight,
                                    grl::NoNormalize, Scalar, grl::Trainable>;
  constexpr bool sparse = Layer::sparse;
  const auto& csr = random_graph(n);
  const std::vector<Scalar> dense = sparse ? std::vector<Scalar>{} : dense_of(csr);
  const auto adj = sparse ? grl::AdjacencyView<Scalar>::from_csr(csr) : grl::AdjacencyView<Scalar>::from_dense(n, dense.data());
  Layer layer(n);
  std::vector<Scalar> p(Layer::parameter_count), g(Layer::parameter_count);
  grl::Rng rng(1);
  Layer::init_parameters(p.data(), rng);
  const auto x = random_values(static_cast<std::size_t>(n) * F, 2);
  const auto dy = random_values(static_cast<std::size_t>(n) * F, 3);
  layer.forward(p.data(), x.data(), n, adj);
  for (auto _ : state) {
    if (backward)
      benchmark::DoNotOptimize(layer.backward(p.data(), g.data(), dy.data(), true));
    else
      benchmark::DoNotOptimize(layer.forward(p.data(), x.data(), n, adj));
    benchmark::ClobberMemory();
  }
  const double nnz = csr.nonzeros();
  const double adj_bytes = sparse ? nnz * 8 + (n + 1) * 4.0 : 4.0 * n * n;
  set_rates(state, sage_flops(n, nnz - n, F, sparse, backward), gat_bytes(n, adj_bytes, F, 2 * F, F, backward));
  state.counters["nnz"] = nnz;
}

// ---- a D3QN agent with a graph-attention block ------------------------------------------

constexpr int N = 40, F8 = 8;
struct GatArchitecture : grl::ReferenceArchitecture {
  using graph_conv = grl::GraphAttention<32, 4, grl::ReLU, grl::Mean>;
};
using GatD3QN = grl::D3QNAgent<N, F8, 3, float, GatArchitecture>;
using Obs = grl::GraphObservation<N, F8, float>;

// bench_agent.cpp's ramp-like scene: 20 HVs and 20 AVs all present, every AV–AV pair linked,
// AV–HV links within a 20 m window, self-loops.
Obs ramp_like_observation(grl::Rng& rng) {
  Obs o;
  std::array<double, N> x{};
  for (int n = 0; n < N; ++n) {
    x[n] = rng.uniform01();
    o.features(n, 0) = static_cast<float>(rng.uniform01());
    o.features(n, 1) = static_cast<float>(x[n]);
    o.features(n, 2 + static_cast<int>(rng.below(3))) = 1.0f;
    if (n >= 20) o.features(n, 5 + static_cast<int>(rng.below(3))) = 1.0f;
    o.adjacency(n, n) = 1;
    o.mask(n) = n >= 20 ? 1 : 0;
  }
  for (int i = 20; i < N; ++i)
    for (int j = 0; j < N; ++j)
      if ((j >= 20 || std::abs(x[i] - x[j]) < 0.04) && i != j) o.adjacency(i, j) = o.adjacency(j, i) = 1;
  return o;
}

std::vector<Obs> scenes(int count, std::uint64_t seed) {
  grl::Rng rng(seed);
  std::vector<Obs> out;
  for (int i = 0; i < count; ++i) out.push_back(ramp_like_observation(rng));
  return out;
}

// Nominal FLOP of one 40-node forward, every row computed (as bench_agent.cpp's count for
// the GCN network): encoder 8→32→32, attention 32 → 4 heads x 32 (Mean) with dense 40 x 40
// attention, FC 32→32, policy 64→32→32, dueling head 32→4.
double gat_network_flops() {
  const double mlp = 2.0 * N * (8 * 32 + 32 * 32 + 32 * 32 + 64 * 32 + 32 * 32 + 32 * 4);
  return mlp + gat_flops(N, double(N) * N, 32, 4, 128, 32, false);
}

grl::AgentParameters bench_parameters() {
  grl::AgentParameters p;
  p.replay_capacity = 4096;
  p.replay_start_size = 1'000'000'000;  // observe() never updates: the benchmark calls update()
  p.random_steps = 0;
  p.exploration = grl::ExplorationMode::joint;
  return p;
}

void BM_Act_GAT(benchmark::State& state) {
  GatD3QN agent(bench_parameters());
  const auto obs = scenes(16, 1);
  std::size_t i = 0;
  for (auto _ : state) {
    auto a = agent.act(obs[i++ & 15]);
    benchmark::DoNotOptimize(a);
  }
  state.counters["flops"] = benchmark::Counter(gat_network_flops(), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Update_GAT(benchmark::State& state) {
  auto p = bench_parameters();
  p.target_update_tau = 0.01;
  GatD3QN agent(p);
  const auto obs = scenes(64, 2);
  const grl::ActionVector<N> a = grl::ActionVector<N>::Ones();
  for (int t = 0; t < 2048; ++t)
    agent.observe(obs[t & 63], a, 1.0, obs[(t + 1) & 63], grl::StepResult{1.0, t % 200 == 199, false});
  for (auto _ : state) {
    benchmark::DoNotOptimize(agent.update());
    agent.sync_target();
  }
  // Double target: target and online Q(s'), online Q(s), backward ≈ 2 forwards (as bench_agent).
  state.counters["flops"] =
      benchmark::Counter(5.0 * 32 * gat_network_flops(), benchmark::Counter::kIsIterationInvariantRate);
}

template <int F>
void register_f() {
  const std::string f = "/" + std::to_string(F);
  for (int n : {8, 40, 128, 1024}) {
    const std::string s = "/" + std::to_string(n) + f;
    using grl::Concat, grl::DenseAggregation;
    benchmark::RegisterBenchmark(("BM_GAT_Dense" + s).c_str(),
                                 [n](benchmark::State& st) { gat<F, 1, Concat, DenseAggregation>(st, n, false); });
    benchmark::RegisterBenchmark(("BM_GAT_Dense_Backward" + s).c_str(),
                                 [n](benchmark::State& st) { gat<F, 1, Concat, DenseAggregation>(st, n, true); });
    benchmark::RegisterBenchmark(("BM_SAGE_Dense" + s).c_str(),
                                 [n](benchmark::State& st) { sage<F, DenseAggregation>(st, n, false); });
  }
  for (int n : {8, 40, 128, 1024, 16384}) {
    const std::string s = "/" + std::to_string(n) + f;
    using grl::Concat, grl::SparseAggregation;
    benchmark::RegisterBenchmark(("BM_GAT_CSR" + s).c_str(),
                                 [n](benchmark::State& st) { gat<F, 1, Concat, SparseAggregation>(st, n, false); });
    benchmark::RegisterBenchmark(("BM_GAT_CSR_Backward" + s).c_str(),
                                 [n](benchmark::State& st) { gat<F, 1, Concat, SparseAggregation>(st, n, true); });
    benchmark::RegisterBenchmark(("BM_SAGE_CSR" + s).c_str(),
                                 [n](benchmark::State& st) { sage<F, SparseAggregation>(st, n, false); });
    benchmark::RegisterBenchmark(("BM_SAGE_CSR_Backward" + s).c_str(),
                                 [n](benchmark::State& st) { sage<F, SparseAggregation>(st, n, true); });
  }
}

template <class Combine, class Agg>
void register_heads(const char* name) {
  const std::string s = std::string(name) + "/40/32/4";
  benchmark::RegisterBenchmark(s.c_str(), [](benchmark::State& st) { gat<32, 4, Combine, Agg>(st, 40, false); });
  benchmark::RegisterBenchmark((std::string(name) + "_Backward/40/32/4").c_str(),
                               [](benchmark::State& st) { gat<32, 4, Combine, Agg>(st, 40, true); });
}

const bool registered = [] {
  register_f<8>();
  register_f<32>();
  register_f<64>();
  register_heads<grl::Concat, grl::DenseAggregation>("BM_GAT_Dense_Concat");
  register_heads<grl::Mean, grl::DenseAggregation>("BM_GAT_Dense_Mean");
  register_heads<grl::Mean, grl::SparseAggregation>("BM_GAT_CSR_Mean");
  benchmark::RegisterBenchmark("BM_Act/d3qn_gat", BM_Act_GAT);
  benchmark::RegisterBenchmark("BM_Update/d3qn_gat", BM_Update_GAT)->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
