#pragma once
// Graph convolution y = act(Â·x·W + b) (Kipf & Welling 2017, PyG GCNConv) over a batch of
// graphs stored as per-graph blocks. Â is normalised once per graph by GraphBatch; this layer
// only aggregates. Aggregation runs first (H = Â·x, then H·W) so backward reuses H for dW.

#include <grl/graph/adjacency.hpp>
#include <grl/nn/activation.hpp>
#include <grl/nn/concepts.hpp>
#include <grl/nn/init.hpp>
#include <grl/nn/kernels.hpp>
#include <grl/nn/layer_ops.hpp>
#include <grl/nn/parameter_blocks.hpp>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace grl {

/// A bound GraphConv layer. Parameters: W (In x Out row-major), then b (Out) if WithBias.
template <int In, int Out, Activation Act, BiasPolicy BiasP, AggregationPolicy Agg, class Scalar,
          Capability Cap>
class GraphConvLayer {
  static_assert(In > 0, "GraphConv: input width must be positive");
  static_assert(Out > 0, "GraphConv: output width must be positive");

 public:
  static constexpr int input_width = In;
  static constexpr int output_width = Out;
  static constexpr bool has_bias = BiasP::enabled;
  static constexpr bool sparse = std::is_same_v<Agg, SparseAggregation>;
  static constexpr bool self_loops_only = std::is_same_v<Agg, SelfLoopAggregation>;
  static constexpr std::size_t weight_count = static_cast<std::size_t>(In) * Out;
  static constexpr std::size_t parameter_count = weight_count + (has_bias ? Out : 0);
  static constexpr const char* kind = "graph_conv";
  static constexpr auto parameter_blocks = linear_blocks<has_bias>(In, Out);
  using scalar_type = Scalar;
  using capability = Cap;
  using activation = Act;
  using aggregation = Agg;

  explicit GraphConvLayer(int max_rows) : max_rows_(max_rows) {
    if (max_rows < 1)
      throw std::invalid_argument("GraphConvLayer: max_rows = " + std::to_string(max_rows) +
                                  ", expected >= 1");
    h_.assign(static_cast<std::size_t>(max_rows) * In, Scalar(0));
    y_.assign(static_cast<std::size_t>(max_rows) * Out, Scalar(0));
    if constexpr (Cap::trainable) {
      if constexpr (!Act::is_identity) dz_.assign(y_.size(), Scalar(0));
      dh_.assign(h_.size(), Scalar(0));
      dx_.assign(h_.size(), Scalar(0));
      wt_.assign(weight_count, Scalar(0));
    }
  }

  static void init_parameters(Scalar* p, Rng& rng) { init_uniform_fan_in(p, parameter_count, In, rng); }

  /// y = act(Â·x·W + b) for the graphs of adj; x has adj.rows() rows (rows must equal it).
  const Scalar* forward(const Scalar* p, const Scalar* x, int rows, const AdjacencyView<Scalar>& adj) {
    check(rows, adj);
    adj_ = adj;
    const int n = adj.nodes;
    for (int b = 0; b < adj.graphs; ++b) {
      const Scalar* xb = x + static_cast<std::ptrdiff_t>(b) * n * In;
      Scalar* hb = h_.data() + static_cast<std::ptrdiff_t>(b) * n * In;
      if constexpr (sparse) {
        const CsrView<Scalar> a = adj.csr_block(b);
        kernels::csr_gather<In>(n, a.row_ptr, a.col, a.val, xb, In, hb, In);
      } else if constexpr (self_loops_only) {
        present_rows(adj.dense_block(b), n, xb, hb);
      } else {
        // Â is column-major: element (m, t) at t*n + m.
        kernels::gemm<In>(n, n, adj.dense_block(b), 1, n, xb, In, hb, In, false);
      }
    }
    kernels::gemm<Out>(rows, In, h_.data(), In, 1, p, Out, y_.data(), Out, false,
                       has_bias ? p + weight_count : nullptr);
    layer_ops::activate<Act>(y_.data(), static_cast<std::ptrdiff_t>(rows) * Out);
    return y_.data();
  }

  /// SETS the gradient block g from dL/dy of the last forward; returns dL/dx or nullptr.
  /// Uses Âᵀ (not Â), so it is exact for non-symmetric adjacencies too.
  const Scalar* backward(const Scalar* p, Scalar* g, const Scalar* dy, bool need_input_grad = true)
    requires Cap::trainable
  {
    const int rows = adj_.rows();
    const Scalar* dz = layer_ops::activation_backward<Act>(y_.data(), dy, dz_.data(),
                                                          static_cast<std::ptrdiff_t>(rows) * Out);
    kernels::gemm<Out>(In, rows, h_.data(), 1, In, dz, Out, g, Out, false);
    if constexpr (has_bias) layer_ops::bias_gradient<Out>(dz, rows, g + weight_count);
    if (!need_input_grad) return nullptr;
    layer_ops::transpose<In, Out>(p, wt_.data());
    kernels::gemm<In>(rows, Out, dz, Out, 1, wt_.data(), In, dh_.data(), In, false);
    const int n = adj_.nodes;
    for (int b = 0; b < adj_.graphs; ++b) {
      const Scalar* dhb = dh_.data() + static_cast<std::ptrdiff_t>(b) * n * In;
      Scalar* dxb = dx_.data() + static_cast<std::ptrdiff_t>(b) * n * In;
      if constexpr (sparse) {
        const CsrView<Scalar> a = adj_.csr_block(b);
        kernels::set_zero<In>(n, dxb, In);
        kernels::csr_scatter_transposed<In>(n, a.row_ptr, a.col, a.val, dhb, In, dxb, In);
      } else if constexpr (self_loops_only) {
        present_rows(adj_.dense_block(b), n, dhb, dxb);  // the identity on present rows is symmetric
      } else {
        // Âᵀ: element (m, t) is Â(t, m), at m*n + t in column-major storage.
        kernels::gemm<In>(n, n, adj_.dense_block(b), n, 1, dhb, In, dxb, In, false);
      }
    }
    return dx_.data();
  }

  const Scalar* output() const { return y_.data(); }
  /// Â·x of the last forward (rows x In).
  const Scalar* aggregated() const { return h_.data(); }

  std::string describe() const {
    return "GraphConv " + std::to_string(In) + "x" + std::to_string(Out) + " " + BiasP::name +
           " " + Act::name + " " + Agg::name;
  }

 private:
  void check(int rows, const AdjacencyView<Scalar>& adj) const {
    if (rows != adj.rows() || rows > max_rows_)
      throw std::invalid_argument("GraphConvLayer::forward: rows = " + std::to_string(rows) +
                                  ", expected graphs * nodes = " + std::to_string(adj.rows()) +
                                  " and <= max_rows = " + std::to_string(max_rows_));
    if (sparse ? !adj.has_csr() : !adj.has_dense())
      throw std::invalid_argument(std::string("GraphConvLayer::forward: the adjacency has no ") +
                                  (sparse ? "CSR" : "dense") + " form, which this layer (" +
                                  Agg::name + ") reads: build the GraphBatch with AdjacencyForms::" +
                                  (sparse ? "csr" : "dense") + " or ::both");
  }

  /// out_m = in_m where Â_mm != 0 (node m present), else 0; Â column-major n x n.
  static void present_rows(const Scalar* a_hat, int n, const Scalar* in, Scalar* out) {
    for (int m = 0; m < n; ++m) {
      const bool present = a_hat[static_cast<std::ptrdiff_t>(m) * n + m] != Scalar(0);
      for (int c = 0; c < In; ++c) {
        const auto k = static_cast<std::ptrdiff_t>(m) * In + c;
        out[k] = present ? in[k] : Scalar(0);
      }
    }
  }

  int max_rows_;
  AdjacencyView<Scalar> adj_{};
  std::vector<Scalar> h_, y_, dz_, dh_, dx_, wt_;
};

/// GraphConv specification. Defaults follow the paper: ReLU, no bias (PyG's GCNConv has one:
/// pass WithBias), dense per-graph aggregation.
template <int Out, Activation Act = ReLU, BiasPolicy BiasP = NoBias,
          AggregationPolicy Agg = DenseAggregation, int PinnedIn = deduced_width>
struct GraphConv {
  static constexpr int output_width = Out;
  static constexpr int input_width = PinnedIn;
  template <int In, class Scalar, Capability Cap>
  using bind = GraphConvLayer<In, Out, Act, BiasP, Agg, Scalar, Cap>;
  template <int In>
  using from = GraphConv<Out, Act, BiasP, Agg, In>;
};

}  // namespace grl
