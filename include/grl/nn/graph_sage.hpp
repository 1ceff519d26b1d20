#pragma once
// GraphSAGE (Hamilton, Ying & Leskovec, "Inductive Representation Learning on Large Graphs",
// NeurIPS 2017) with the semantics of PyG 2.x's SAGEConv(in, out, aggr, root_weight,
// normalize, bias), followed by grl's activation:
//
//   z_i = W_neigh·reduce_{j in N(i)} x_j + b  (+ W_root·x_i with RootWeight)
//   z_i = z_i / max(||z_i||_2, 1e-12)           (with L2Normalize, as F.normalize)
//   y_i = act(z_i)
//
// reduce is the mean (aggr="mean"; 0 for no neighbours) or the sum (aggr="add").
//
// Self-loops. PyG's neighbourhood is whatever edge_index holds, so a self-loop would put x_i
// into its own mean. grl's observations carry a self-loop on every present node (GraphConv
// needs them), so here N(i) = { j != i : A_ij = 1 }, the adjacency's pattern
// (nn/neighbourhood.hpp) without the diagonal: x_i enters only through the root weight, which
// is PyG's SAGEConv on the graph without self-loops.
//
// Empty rows. A node whose adjacency row is empty (an empty slot: no self-loop, no edges)
// outputs an exact zero row and gets no gradient; PyG would output W_root·x_i + b there.
// A present node without neighbours (only its self-loop) outputs act(W_root·x_i + b).

#include <grl/graph/adjacency.hpp>
#include <grl/nn/activation.hpp>
#include <grl/nn/concepts.hpp>
#include <grl/nn/init.hpp>
#include <grl/nn/kernels.hpp>
#include <grl/nn/layer_ops.hpp>
#include <grl/nn/neighbourhood.hpp>
#include <grl/nn/parameter_blocks.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace grl {

/// A bound GraphSAGE layer. Parameters (in this order in its block): W_neigh, In x Out
/// row-major (the transpose of PyG's lin_l.weight); W_root, In x Out (lin_r.weight, with
/// RootWeight); b, Out values (lin_l.bias, with WithBias).
///
/// @tparam In, Out  input and output widths, > 0
/// @tparam Reduce   Mean or Sum over N(i)
/// @tparam Agg      DenseAggregation (per-graph N x N blocks) or SparseAggregation (CSR)
/// @tparam Cap      Trainable (backward, gradient workspaces) or ForwardOnly
template <int In, int Out, NeighbourReduction Reduce, Activation Act, BiasPolicy BiasP,
          AggregationPolicy Agg, RootPolicy RootP, NormalizePolicy NormP, class Scalar, Capability Cap>
class GraphSageLayer {
  static_assert(In > 0, "GraphSage: input width must be positive");
  static_assert(Out > 0, "GraphSage: output width must be positive");

 public:
  static constexpr int input_width = In;
  static constexpr int output_width = Out;
  static constexpr bool has_bias = BiasP::enabled;
  static constexpr bool has_root = RootP::enabled;
  static constexpr bool normalize = NormP::enabled;
  static constexpr bool mean = std::is_same_v<Reduce, Mean>;
  static constexpr bool sparse = std::is_same_v<Agg, SparseAggregation>;
  static_assert(!std::is_same_v<Agg, SelfLoopAggregation>,
                "GraphSage: SelfLoopAggregation is the GraphConv ablation; use DenseAggregation or SparseAggregation");
  static constexpr std::size_t weight_count = static_cast<std::size_t>(In) * Out;
  static constexpr std::size_t offset_root = weight_count;
  static constexpr std::size_t offset_bias = weight_count * (has_root ? 2 : 1);
  static constexpr std::size_t parameter_count = offset_bias + (has_bias ? Out : 0);
  static constexpr const char* kind = "graph_sage";
  /// PyG SAGEConv's state_dict names: lin_l the neighbours (with the bias), lin_r the root.
  static constexpr auto parameter_blocks = [] {
    constexpr ParameterBlock neigh = weight_block("lin_l.weight", 0, In, Out);
    constexpr ParameterBlock root = weight_block("lin_r.weight", offset_root, In, Out);
    constexpr ParameterBlock bias = vector_block("lin_l.bias", offset_bias, Out);
    if constexpr (has_root && has_bias)
      return std::array{neigh, root, bias};
    else if constexpr (has_root)
      return std::array{neigh, root};
    else if constexpr (has_bias)
      return std::array{neigh, bias};
    else
      return std::array{neigh};
  }();
  /// F.normalize's eps.
  static constexpr double normalize_eps = 1e-12;
  using scalar_type = Scalar;
  using capability = Cap;
  using activation = Act;
  using aggregation = Agg;
  using reduction = Reduce;

  explicit GraphSageLayer(int max_rows) : max_rows_(max_rows) {
    if (max_rows < 1)
      throw std::invalid_argument("GraphSageLayer: max_rows = " + std::to_string(max_rows) +
                                  ", expected >= 1");
    const std::size_t rows = static_cast<std::size_t>(max_rows);
    h_.assign(rows * In, Scalar(0));
    y_.assign(rows * Out, Scalar(0));
    scale_.assign(rows, Scalar(0));
    present_.assign(rows, 0);
    if constexpr (normalize) {
      z_.assign(rows * Out, Scalar(0));
      norm_.assign(rows, Scalar(0));
    }
    if constexpr (!sparse) tile_.assign(static_cast<std::size_t>(R) * rows, Scalar(0));
    if constexpr (Cap::trainable) {
      dz_.assign(y_.size(), Scalar(0));
      dh_.assign(h_.size(), Scalar(0));
      dx_.assign(h_.size(), Scalar(0));
      wt_.assign(weight_count, Scalar(0));
    }
  }

  /// PyG's Linear default (both lin_l and lin_r): uniform in ±1/sqrt(In), bias included.
  static void init_parameters(Scalar* p, Rng& rng) { init_uniform_fan_in(p, parameter_count, In, rng); }

  /// y (rows x Out) for the graphs of adj; rows must equal adj.rows(). x is kept for backward.
  const Scalar* forward(const Scalar* p, const Scalar* x, int rows, const AdjacencyView<Scalar>& adj) {
    check(rows, adj);
    adj_ = adj;
    x_ = x;
    const int n = adj.nodes;
    for (int b = 0; b < adj.graphs; ++b) {
      const std::ptrdiff_t r0 = static_cast<std::ptrdiff_t>(b) * n;
      if constexpr (sparse)
        aggregate_csr(adj.csr_block(b), x + r0 * In, h_.data() + r0 * In, r0);
      else
        aggregate_dense(n, adj.dense_block(b), x + r0 * In, h_.data() + r0 * In, r0);
    }
    Scalar* z = normalize ? z_.data() : y_.data();
    kernels::gemm<Out>(rows, In, h_.data(), In, 1, p, Out, z, Out, false, has_bias ? p + offset_bias : nullptr);
    if constexpr (has_root) kernels::gemm<Out>(rows, In, x, In, 1, p + offset_root, Out, z, Out, true);
    if constexpr (normalize)
      for (int i = 0; i < rows; ++i) {
        Scalar* zi = z + static_cast<std::ptrdiff_t>(i) * Out;
        Scalar* yi = y_.data() + static_cast<std::ptrdiff_t>(i) * Out;
        const Scalar norm = std::sqrt(kernels::dot<Out>(zi, zi));
        norm_[i] = norm;
        const Scalar inv = Scalar(1) / std::max(norm, Scalar(normalize_eps));
        for (int c = 0; c < Out; ++c) yi[c] = zi[c] *= inv;
      }
    // The activation over the whole block (vectorised), then the empty rows set to 0.
    layer_ops::activate<Act>(y_.data(), static_cast<std::ptrdiff_t>(rows) * Out);
    for (int i = 0; i < rows; ++i)
      if (!present_[i]) std::fill_n(y_.data() + static_cast<std::ptrdiff_t>(i) * Out, Out, Scalar(0));
    return y_.data();
  }

  /// SETS the gradient block g from dL/dy of the last forward; returns dL/dx or nullptr.
  const Scalar* backward(const Scalar* p, Scalar* g, const Scalar* dy, bool need_input_grad = true)
    requires Cap::trainable
  {
    const int rows = adj_.rows();
    // dz over the whole block (vectorised, as in GraphConv), then 0 on the empty rows.
    const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(rows) * Out;
    const Scalar* dza = layer_ops::activation_backward<Act>(y_.data(), dy, dz_.data(), count);
    if (dza != dz_.data()) std::copy_n(dza, count, dz_.data());
    for (int i = 0; i < rows; ++i) {
      const std::ptrdiff_t o = static_cast<std::ptrdiff_t>(i) * Out;
      Scalar* dzi = dz_.data() + o;
      if (!present_[i]) {
        std::fill_n(dzi, Out, Scalar(0));
        continue;
      }
      if constexpr (normalize) {
        // ẑ = z / ||z||: dz = (dẑ - ẑ (ẑ·dẑ)) / ||z||; below eps the map is z / eps.
        if (norm_[i] > Scalar(normalize_eps)) {
          const Scalar* zi = z_.data() + o;
          const Scalar proj = kernels::dot<Out>(zi, dzi);
          for (int c = 0; c < Out; ++c) dzi[c] = (dzi[c] - zi[c] * proj) / norm_[i];
        } else {
          for (int c = 0; c < Out; ++c) dzi[c] /= Scalar(normalize_eps);
        }
      }
    }
    kernels::gemm<Out>(In, rows, h_.data(), 1, In, dz_.data(), Out, g, Out, false);
    if constexpr (has_root) kernels::gemm<Out>(In, rows, x_, 1, In, dz_.data(), Out, g + offset_root, Out, false);
    if constexpr (has_bias) layer_ops::bias_gradient<Out>(dz_.data(), rows, g + offset_bias);
    if (!need_input_grad) return nullptr;
    // dH = dz W_neighᵀ, scaled by the mean's 1/|N(i)|; dX = dz W_rootᵀ + (pattern)ᵀ dH.
    layer_ops::transpose<In, Out>(p, wt_.data());
    kernels::gemm<In>(rows, Out, dz_.data(), Out, 1, wt_.data(), In, dh_.data(), In, false);
    for (int i = 0; i < rows; ++i)
      for (int c = 0; c < In; ++c) dh_[static_cast<std::ptrdiff_t>(i) * In + c] *= scale_[i];
    if constexpr (has_root) {
      layer_ops::transpose<In, Out>(p + offset_root, wt_.data());
      kernels::gemm<In>(rows, Out, dz_.data(), Out, 1, wt_.data(), In, dx_.data(), In, false);
    } else {
      std::fill_n(dx_.data(), static_cast<std::ptrdiff_t>(rows) * In, Scalar(0));
    }
    const int n = adj_.nodes;
    for (int b = 0; b < adj_.graphs; ++b) {
      const std::ptrdiff_t r0 = static_cast<std::ptrdiff_t>(b) * n;
      const Scalar* dhb = dh_.data() + r0 * In;
      Scalar* dxb = dx_.data() + r0 * In;
      if constexpr (sparse) {
        neighbourhood::csr_pattern_scatter<In>(adj_.csr_block(b), true, dhb, In, dxb, In);
      } else {
        const Scalar* a = adj_.dense_block(b);
        for (int t0 = 0; t0 < n; t0 += R) {
          const int valid = std::min(R, n - t0);
          neighbourhood::pattern_tile<R>(n, a, t0, valid, true, tile_.data());
          // dX_j += Σ_r tile(r, j) dH_r: tileᵀ (n x valid, a_m R, a_t 1) · dH rows t0...
          kernels::gemm<In>(n, valid, tile_.data(), R, 1, dhb + static_cast<std::ptrdiff_t>(t0) * In, In, dxb, In,
                            true);
        }
      }
    }
    return dx_.data();
  }

  const Scalar* output() const { return y_.data(); }
  /// reduce_{j in N(i)} x_j of the last forward (rows x In).
  const Scalar* aggregated() const { return h_.data(); }

  std::string describe() const {
    return "GraphSage " + std::to_string(In) + "x" + std::to_string(Out) + " " + Reduce::name + " " +
           RootP::name + " " + NormP::name + " " + BiasP::name + " " + Act::name + " " + Agg::name;
  }

 private:
  static constexpr int R = neighbourhood::tile_rows<Scalar>;

  // Row i (global row g0 + i) of a graph: its count of neighbours gives the reduction's scale.
  void finish_row(std::ptrdiff_t row, int neighbours, bool present, Scalar* hi) {
    present_[row] = present;
    scale_[row] = mean ? (neighbours > 0 ? Scalar(1) / Scalar(neighbours) : Scalar(0)) : Scalar(1);
    if constexpr (mean)
      for (int c = 0; c < In; ++c) hi[c] *= scale_[row];
  }

  void aggregate_dense(int n, const Scalar* a, const Scalar* xb, Scalar* hb, std::ptrdiff_t g0) {
    for (int t0 = 0; t0 < n; t0 += R) {
      const int valid = std::min(R, n - t0);
      neighbourhood::pattern_tile<R>(n, a, t0, valid, true, tile_.data());
      // H rows t0.. = tile (valid x n, column-major: a_m 1, a_t R) · X of the graph.
      kernels::gemm<In>(valid, n, tile_.data(), 1, R, xb, In, hb + static_cast<std::ptrdiff_t>(t0) * In, In, false);
      for (int r = 0; r < valid; ++r) {
        int cnt = 0;
        for (int j = 0; j < n; ++j) cnt += tile_[static_cast<std::ptrdiff_t>(j) * R + r] != Scalar(0);
        const int i = t0 + r;
        const bool present = cnt > 0 || a[static_cast<std::ptrdiff_t>(i) * n + i] != Scalar(0);
        finish_row(g0 + i, cnt, present, hb + static_cast<std::ptrdiff_t>(i) * In);
      }
    }
  }

  void aggregate_csr(const CsrView<Scalar>& a, const Scalar* xb, Scalar* hb, std::ptrdiff_t g0) {
    neighbourhood::csr_pattern_gather<In>(a, true, xb, In, hb, In);
    for (int i = 0; i < a.rows; ++i)
      finish_row(g0 + i, neighbourhood::csr_neighbours_excluding_self(a, i), a.row_ptr[i + 1] > a.row_ptr[i],
                 hb + static_cast<std::ptrdiff_t>(i) * In);
  }

  void check(int rows, const AdjacencyView<Scalar>& adj) const {
    if (rows != adj.rows() || rows > max_rows_)
      throw std::invalid_argument("GraphSageLayer::forward: rows = " + std::to_string(rows) +
                                  ", expected graphs * nodes = " + std::to_string(adj.rows()) +
                                  " and <= max_rows = " + std::to_string(max_rows_));
    if (sparse ? !adj.has_csr() : !adj.has_dense())
      throw std::invalid_argument(std::string("GraphSageLayer::forward: the adjacency has no ") +
                                  (sparse ? "CSR" : "dense") + " form, which this layer (" + Agg::name +
                                  ") reads: build the GraphBatch with AdjacencyForms::" +
                                  (sparse ? "csr" : "dense") + " or ::both");
  }

  int max_rows_;
  AdjacencyView<Scalar> adj_{};
  const Scalar* x_ = nullptr;
  std::vector<Scalar> h_, y_, z_, norm_, scale_, tile_;
  std::vector<unsigned char> present_;
  std::vector<Scalar> dz_, dh_, dx_, wt_;
};

/// GraphSage specification: Out outputs, neighbour reduction, activation and PyG's options.
/// Defaults follow PyG's SAGEConv (mean, root weight, bias, no normalisation) with grl's ReLU.
///
/// @tparam Out     output width
/// @tparam Reduce  Mean or Sum (a NeighbourReduction)
/// @tparam Act     an Activation
/// @tparam BiasP   WithBias (PyG's default) or NoBias
/// @tparam Agg     DenseAggregation or SparseAggregation (CSR)
/// @tparam RootP   RootWeight (PyG's default) or NoRootWeight
/// @tparam NormP   NoNormalize (PyG's default) or L2Normalize
template <int Out, NeighbourReduction Reduce = Mean, Activation Act = ReLU, BiasPolicy BiasP = WithBias,
          AggregationPolicy Agg = DenseAggregation, RootPolicy RootP = RootWeight,
          NormalizePolicy NormP = NoNormalize, int PinnedIn = deduced_width>
struct GraphSage {
  static constexpr int output_width = Out;
  static constexpr int input_width = PinnedIn;
  template <int In, class Scalar, Capability Cap>
  using bind = GraphSageLayer<In, Out, Reduce, Act, BiasP, Agg, RootP, NormP, Scalar, Cap>;
  template <int In>
  using from = GraphSage<Out, Reduce, Act, BiasP, Agg, RootP, NormP, In>;
};

}  // namespace grl
