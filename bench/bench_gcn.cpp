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

#include <grl/graph/adjacency.hpp>
#include <grl/graph/csr.hpp>
#include <grl/graph/gcn_norm.hpp>
#include <grl/nn/dense.hpp>
#include <grl/nn/graph_conv.hpp>
#include <grl/nn/kernels.hpp>
#include <grl/nn/random.hpp>

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

namespace {

using Scalar = float;
constexpr double kAverageDegree = 8;  // edges per node, self-loop included

// A random undirected graph with self-loops and about kAverageDegree entries per row,
// normalised. Generated once per size and kept (benchmarks are registered per F).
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
  } else {  // sparse sampling: (degree - 1) / 2 random partners per node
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
  cache.emplace_back(n, grl::gcn_norm(grl::CsrMatrix<Scalar>::from_sorted_triplets(n, rows, cols, ones)));
  return cache.back().second;
}

std::vector<Scalar> dense_of(const grl::CsrMatrix<Scalar>& m) {
  const int n = m.rows();
  std::vector<Scalar> d(static_cast<std::size_t>(n) * n, 0);
  for (int i = 0; i < n; ++i)
    for (int k = m.row_ptr()[i]; k < m.row_ptr()[i + 1]; ++k) d[m.col()[k] * n + i] = m.values()[k];  // column-major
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

template <int F, class Agg>
void gcn(benchmark::State& state, int n, bool backward) {
  using Layer = grl::GraphConvLayer<F, F, grl::ReLU, grl::NoBias, Agg, Scalar, grl::Trainable>;
  constexpr bool sparse = std::is_same_v<Agg, grl::SparseAggregation>;
  const auto& csr = random_graph(n);
  const std::vector<Scalar> dense = sparse ? std::vector<Scalar>{} : dense_of(csr);
  auto adj = grl::AdjacencyView<Scalar>::from_csr(csr);
  if (!sparse) adj = grl::AdjacencyView<Scalar>::from_dense(n, dense.data());
  Layer layer(n);
  std::vector<Scalar> p(Layer::parameter_count), g(Layer::parameter_count);
  grl::Rng rng(1);
  Layer::init_parameters(p.data(), rng);
  const auto x = random_values(static_cast<std::size_t>(n) * F, 2);
  const auto dy = random_values(static_cast<std::size_t>(n) * F, 3);
  layer.forward(p.data(), x.data(), n, adj);
  for (auto _ : state) {
    if (backward) {
      benchmark::DoNotOptimize(layer.backward(p.data(), g.data(), dy.data(), true));
    } else {
      benchmark::DoNotOptimize(layer.forward(p.data(), x.data(), n, adj));
    }
    benchmark::ClobberMemory();
  }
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
  const auto& csr = random_graph(n);
  const auto d = dense_of(csr);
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
  const auto& csr = random_graph(n);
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
  state.counters["edge_macs"] =
      benchmark::Counter(nnz * F * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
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
