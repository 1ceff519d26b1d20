// GCN kernel benchmarks: one GraphConv layer (aggregation Â·X, then ·W, F -> F, no bias,
// ReLU) forward and backward, dense per-graph Â and CSR, plus Dense layers of the reference
// network. Counters: flops (2 per multiply-add) and bytes (compulsory traffic model) as rates.
//
//   grl-bench --benchmark_filter='BM_(GCN|Dense|CSR)' --benchmark_min_time=0.05

// GCC 12 reports false "may be used uninitialized" warnings inside Eigen's own AVX-512 GEMM
// (_mm512_undefined_ps in its packing and kernel code), used here by the runtime-size
// baseline only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "fixtures.hpp"

#include <grl/nn/dense.hpp>
#include <grl/nn/graph_conv.hpp>
#include <grl/nn/kernels.hpp>
#include <grl/core/rng.hpp>

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

namespace {

using grl_bench::normalised_random_graph;
using grl_bench::random_values;
using grl_bench::Scalar;
using grl_bench::set_rates;

// One GraphConv layer on the normalised random graph (Â's values), timed by the shared loop.
template <int F, class Agg>
void gcn(benchmark::State& state, int n, bool backward) {
  using Layer = grl::GraphConvLayer<F, F, grl::ReLU, grl::NoBias, Agg, Scalar, grl::Trainable>;
  constexpr bool sparse = Layer::sparse;
  const auto& csr = normalised_random_graph(n);
  grl_bench::time_graph_layer<Layer>(state, csr, backward);
  const double nnz = csr.nonzeros();
  const double nf = double(n) * F, ff = double(F) * F;
  // Aggregation reads Â (dense: n², CSR: values + columns + row pointers) and X; the
  // transform reads W. Forward writes H and Y; backward reads H, dY, Y and writes dW, dH, dX.
  const double agg_flops = sparse ? 2 * nnz * F : 2.0 * n * n * F;
  const double adj_bytes = sparse ? nnz * 8 + (n + 1) * 4.0 : 4.0 * n * n;
  if (backward) {
    set_rates(state, agg_flops + 4 * n * ff, adj_bytes + 4 * (6 * nf + 2 * ff));
  } else {
    set_rates(state, agg_flops + 2 * n * ff, adj_bytes + 4 * (3 * nf + ff));
  }
  state.counters["nnz"] = nnz;
}

// The same forward with Eigen's runtime-size products (the "runtime-size variant").
template <int F>
void gcn_eigen_dynamic(benchmark::State& state, int n) {
  using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const auto d = grl_bench::dense_of(normalised_random_graph(n));
  const Mat A = Eigen::Map<const Eigen::MatrixXf>(d.data(), n, n);
  const Mat X = Mat::Random(n, F), W = Mat::Random(F, F);
  Mat H(n, F), Y(n, F);
  for (auto _ : state) {
    H.noalias() = A * X;
    Y.noalias() = H * W;
    Y = Y.cwiseMax(Scalar(0));
    benchmark::DoNotOptimize(Y.data());
    benchmark::ClobberMemory();
  }
  const double nf = double(n) * F, ff = double(F) * F;
  set_rates(state, 2.0 * n * n * F + 2 * n * ff, 4.0 * n * n + 4 * (3 * nf + ff));
}

// CSR aggregation alone (Â·X): the memory-bound kernel of large sparse graphs.
template <int F>
void csr_aggregate(benchmark::State& state, int n) {
  const auto& csr = normalised_random_graph(n);
  const auto x = random_values(static_cast<std::size_t>(n) * F, 2);
  std::vector<Scalar> h(static_cast<std::size_t>(n) * F);
  for (auto _ : state) {
    grl::kernels::csr_gather<F>(n, csr.row_ptr().data(), csr.col().data(), csr.values().data(), x.data(), F,
                                h.data(), F);
    benchmark::DoNotOptimize(h.data());
    benchmark::ClobberMemory();
  }
  const double nnz = csr.nonzeros();
  set_rates(state, 2 * nnz * F, nnz * 8 + (n + 1) * 4.0 + 2.0 * n * F * 4);
  grl_bench::set_rate(state, "edge_macs", nnz * F);
}

template <int In, int Out>
void dense_layer(benchmark::State& state, int rows) {
  using Layer = grl::DenseLayer<In, Out, grl::ReLU, grl::WithBias, Scalar, grl::ForwardOnly>;
  Layer layer(rows);
  std::vector<Scalar> p(Layer::parameter_count);
  grl::Rng rng(1);
  Layer::init_parameters(p.data(), rng);
  const auto x = random_values(static_cast<std::size_t>(rows) * In, 2);
  for (auto _ : state) {
    benchmark::DoNotOptimize(layer.forward(p.data(), x.data(), rows));
    benchmark::ClobberMemory();
  }
  set_rates(state, 2.0 * rows * In * Out, 4.0 * (rows * In + In * Out + Out + rows * Out));
}

template <int F>
void register_f() {
  const std::string f = "/" + std::to_string(F);
  for (int n : {8, 40, 128, 1024}) {
    const std::string s = "/" + std::to_string(n) + f;
    benchmark::RegisterBenchmark(("BM_GCN_Dense" + s).c_str(), [n](benchmark::State& st) {
      gcn<F, grl::DenseAggregation>(st, n, false);
    });
    benchmark::RegisterBenchmark(("BM_GCN_Dense_Backward" + s).c_str(), [n](benchmark::State& st) {
      gcn<F, grl::DenseAggregation>(st, n, true);
    });
    benchmark::RegisterBenchmark(("BM_GCN_Dense_EigenDynamic" + s).c_str(),
                                 [n](benchmark::State& st) { gcn_eigen_dynamic<F>(st, n); });
  }
  for (int n : {8, 40, 128, 1024, 16384}) {
    const std::string s = "/" + std::to_string(n) + f;
    benchmark::RegisterBenchmark(("BM_GCN_CSR" + s).c_str(), [n](benchmark::State& st) {
      gcn<F, grl::SparseAggregation>(st, n, false);
    });
    benchmark::RegisterBenchmark(("BM_GCN_CSR_Backward" + s).c_str(), [n](benchmark::State& st) {
      gcn<F, grl::SparseAggregation>(st, n, true);
    });
    benchmark::RegisterBenchmark(("BM_CSR_Aggregate" + s).c_str(), [n](benchmark::State& st) { csr_aggregate<F>(st, n); });
  }
}

template <int In, int Out>
void register_dense() {
  for (int rows : {40, 1280}) {
    const std::string s = "/" + std::to_string(In) + "/" + std::to_string(Out) + "/" + std::to_string(rows);
    benchmark::RegisterBenchmark(("BM_Dense" + s).c_str(), [rows](benchmark::State& st) { dense_layer<In, Out>(st, rows); });
  }
}

const bool registered = [] {
  register_f<8>();
  register_f<32>();
  register_f<64>();
  register_f<128>();
  register_dense<8, 32>();
  register_dense<32, 32>();
  register_dense<64, 32>();
  register_dense<32, 3>();
  register_dense<32, 4>();
  return true;
}();

}  // namespace
