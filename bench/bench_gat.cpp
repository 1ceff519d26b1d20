// Graph attention and GraphSAGE benchmarks: one GraphAttention layer (F -> F, bias, ReLU;
// one head, and 4 heads under Concat and Mean) and one GraphSage layer (F -> F, mean, root
// weight, bias, ReLU), forward and backward, dense per-graph blocks and CSR, on the same
// random graphs as bench_gcn.cpp; and the act / update cost of a D3QN agent whose graph block
// is GraphAttention<32, 4, ReLU, Mean> (example 09's architecture). Counters: flops and bytes
// as rates, with the models stated at gat_flops / sage_flops below.
//
//   grl-bench --benchmark_filter='BM_(GAT|SAGE)' --benchmark_min_time=0.05
//   grl-bench --benchmark_filter='BM_(Act|Update)/d3qn' --benchmark_min_time=0.2

#include "fixtures.hpp"

#include <grl/nn/graph_attention.hpp>
#include <grl/nn/graph_sage.hpp>
#include <grl/rl/agents.hpp>

#include <benchmark/benchmark.h>

#include <string>

namespace {

using grl_bench::random_graph;
using grl_bench::Scalar;
using grl_bench::set_rates;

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
  grl_bench::time_graph_layer<Layer>(state, csr, backward);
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
  grl_bench::time_graph_layer<Layer>(state, csr, backward);
  const double nnz = csr.nonzeros();
  const double adj_bytes = sparse ? nnz * 8 + (n + 1) * 4.0 : 4.0 * n * n;
  set_rates(state, sage_flops(n, nnz - n, F, sparse, backward), gat_bytes(n, adj_bytes, F, 2 * F, F, backward));
  state.counters["nnz"] = nnz;
}

// ---- a D3QN agent with a graph-attention block ------------------------------------------

constexpr int N = grl_bench::ramp_slots;
// grl::GatArchitecture: GraphAttention<32, 4, ReLU, Mean> in the reference network's graph_conv slot.
using GatD3QN = grl::D3QNAgent<N, grl_bench::ramp_features, 3, float, grl::GatArchitecture>;

// Nominal FLOP of one 40-node forward, every row computed (as bench_agent.cpp's count for
// the GCN network): encoder 8→32→32, attention 32 → 4 heads x 32 (Mean) with dense 40 x 40
// attention, FC 32→32, policy 64→32→32, dueling head 32→4.
double gat_network_flops() {
  const double mlp = 2.0 * N * (8 * 32 + 32 * 32 + 32 * 32 + 64 * 32 + 32 * 32 + 32 * 4);
  return mlp + gat_flops(N, double(N) * N, 32, 4, 128, 32, false);
}

// The agent benchmarks of bench_agent.cpp (the same scenes and settings) for this agent.
void BM_Act_GAT(benchmark::State& state) { grl_bench::time_act<GatD3QN>(state, gat_network_flops()); }

// Double target: target and online Q(s'), online Q(s), backward ≈ 2 forwards (as bench_agent).
void BM_Update_GAT(benchmark::State& state) { grl_bench::time_update<GatD3QN>(state, 5.0 * 32 * gat_network_flops()); }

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
