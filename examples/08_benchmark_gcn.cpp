// Example 08: benchmark your own GCN kernel against grl's with Google Benchmark.
//
// Teaches: how to time a kernel the way bench/ does (set-up outside the timed loop,
// benchmark::DoNotOptimize on the result, a FLOP/s counter), and how to feed a kernel of your
// own from grl's data layout: GraphBatch holds the node features row-major (row b*N + n) and
// each graph's Â as a dense column-major N x N block (or CSR); AdjacencyView points into
// both. Your kernel computes one graph convolution Y = ReLU(Â·X·W) for a batch of graphs;
// grl's GraphConv layer (dense and CSR aggregation) is the baseline. The program first checks
// that your kernel agrees with grl's (exit 1 if not), then runs the benchmarks; all Google
// Benchmark flags work, e.g.
//   example_08_benchmark_gcn --benchmark_min_time=0.5 --benchmark_filter=Mine
// (the smoke test passes --benchmark_min_time=0.01).

#include <grl/grl.hpp>

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace {

constexpr int N = 40, F = 32, Out = 32, B = 32;  // the paper's graph, a batch of 32
using Batch = grl::GraphBatch<N, F>;

// Your kernel: per graph, H = Â·X with Â read from its dense column-major block, then
// Y = ReLU(H·W). Plain loops in the order that walks memory contiguously.
void my_graph_conv(const grl::AdjacencyView<float>& adj, const float* x, const float* w,
                   float* h, float* y) {
  for (int b = 0; b < adj.graphs; ++b) {
    const float* a = adj.dense_block(b);
    const float* xb = x + b * N * F;
    float* hb = h + b * N * F;
    for (int i = 0; i < N * F; ++i) hb[i] = 0;
    for (int j = 0; j < N; ++j)      // column j of Â ...
      for (int i = 0; i < N; ++i) {  // ... scales row j of X into row i of H
        const float aij = a[j * N + i];
        if (aij == 0) continue;
        for (int f = 0; f < F; ++f) hb[i * F + f] += aij * xb[j * F + f];
      }
  }
  const int rows = adj.rows();
  for (int r = 0; r < rows; ++r) {
    float* yr = y + r * Out;
    for (int o = 0; o < Out; ++o) yr[o] = 0;
    for (int f = 0; f < F; ++f)
      for (int o = 0; o < Out; ++o) yr[o] += h[r * F + f] * w[f * Out + o];
    for (int o = 0; o < Out; ++o) yr[o] = yr[o] > 0 ? yr[o] : 0;
  }
}

// B random graphs like the ramp scenario's: 40 slots, about 30 present, random edges.
const Batch& batch() {
  static const Batch b = [] {
    Batch out(B, grl::AdjacencyForms::both);  // dense and CSR Â: both layers read it
    grl::Rng rng(42);
    for (int g = 0; g < B; ++g) {
      grl::GraphObservation<N, F> obs;
      for (int i = 0; i < N; ++i) {
        if (rng.uniform01() < 0.25) continue;  // empty slot
        obs.adjacency(i, i) = 1;
        for (int f = 0; f < F; ++f) obs.features(i, f) = static_cast<float>(rng.uniform(-1, 1));
      }
      for (int i = 0; i < N; ++i)
        for (int j = i + 1; j < N; ++j)
          if (obs.adjacency(i, i) && obs.adjacency(j, j) && rng.uniform01() < 0.2)
            obs.adjacency(i, j) = obs.adjacency(j, i) = 1;
      out.set_graph(g, obs);
    }
    return out;
  }();
  return b;
}

std::vector<float> weights() {
  std::vector<float> w(static_cast<std::size_t>(F) * Out);
  grl::Rng rng(7);
  for (float& v : w) v = static_cast<float>(rng.uniform(-0.3, 0.3));
  return w;
}

// 2 FLOP per multiply-add of the dense formulation (all N*N entries of Â, then ·W); kernels
// that skip zeros (yours, CSR) do less work, so their rate is an effective one.
constexpr double flops = 2.0 * B * (double(N) * N * F + double(N) * F * Out);

void BM_Mine(benchmark::State& state) {
  const auto w = weights();
  std::vector<float> h(B * N * F), y(B * N * Out);
  for (auto _ : state) {
    my_graph_conv(batch().adjacency(), batch().features_data(), w.data(), h.data(), y.data());
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.counters["flops"] = benchmark::Counter(flops, benchmark::Counter::kIsIterationInvariantRate);
}

template <class Agg>
void BM_Grl(benchmark::State& state) {
  const auto w = weights();
  typename grl::GraphConv<Out, grl::ReLU, grl::NoBias, Agg>::template bind<F, float, grl::ForwardOnly>
      layer(B * N);
  for (auto _ : state) {
    const float* y = layer.forward(w.data(), batch().features_data(), B * N, batch().adjacency());
    benchmark::DoNotOptimize(y);
    benchmark::ClobberMemory();
  }
  state.counters["flops"] = benchmark::Counter(flops, benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_Mine);
BENCHMARK(BM_Grl<grl::DenseAggregation>)->Name("BM_Grl/dense");
BENCHMARK(BM_Grl<grl::SparseAggregation>)->Name("BM_Grl/csr");

}  // namespace

int main(int argc, char** argv) {
  // Correctness before speed: your kernel against grl's layer on the same batch.
  const auto w = weights();
  std::vector<float> h(B * N * F), y(B * N * Out);
  my_graph_conv(batch().adjacency(), batch().features_data(), w.data(), h.data(), y.data());
  grl::GraphConv<Out>::bind<F, float, grl::ForwardOnly> reference(B * N);
  const float* expected = reference.forward(w.data(), batch().features_data(), B * N,
                                            batch().adjacency());
  float max_err = 0;
  for (std::size_t i = 0; i < y.size(); ++i) max_err = std::max(max_err, std::abs(y[i] - expected[i]));
  std::printf("my kernel vs grl::GraphConv on %d graphs of %d nodes: max |difference| = %.2g\n",
              B, N, max_err);
  if (max_err > 1e-4f) {
    std::printf("FAILED: expected at most 1e-4\n");
    return 1;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
