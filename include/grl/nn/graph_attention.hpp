#pragma once
// Graph attention (Veličković et al., "Graph Attention Networks", ICLR 2018) with the
// semantics of PyG 2.x's GATConv(in, out, heads, concat, negative_slope=0.2,
// add_self_loops=True, bias=True; dropout=0 and no edge features, PyG's defaults), followed
// by grl's activation:
//
//   X' = X·W (H heads of C columns);  s_j = a_src^h·X'_j^h,  t_i = a_dst^h·X'_i^h
//   α_ij = softmax_{j in N(i)} LeakyReLU_0.2(t_i + s_j);   out_i^h = Σ_j α_ij X'_j^h
//   y_i = act(concat_h out_i^h + b)  or  act(mean_h out_i^h + b)
//
// N(i) is the adjacency's pattern (nn/neighbourhood.hpp): the raw 0/1 adjacency with the
// self-loops grl's observations carry on present nodes. For a present node that is exactly
// PyG's neighbourhood with add_self_loops (its neighbours and itself); the layer adds no
// self-loops of its own, so an adjacency without them attends to the neighbours only. The
// normalised values of Â are not used.
//
// Backward is exact through the softmax; α is recomputed from per-row statistics instead of
// being stored (nn/attention_kernels.hpp).
//
// Empty rows. A node whose adjacency row is empty (an empty slot: no edges, no self-loop)
// outputs an exact zero row: no bias and no activation are applied to it, and it gets no
// gradient. This differs from PyG, which would add a self-loop and output W·x_i + b there;
// grl keeps empty slots zero because downstream code (GraphQNetwork's masking, replay) relies
// on it, as GraphConv without bias does.

#include <grl/graph/adjacency.hpp>
#include <grl/nn/activation.hpp>
#include <grl/nn/attention_kernels.hpp>
#include <grl/nn/concepts.hpp>
#include <grl/nn/init.hpp>
#include <grl/nn/kernels.hpp>
#include <grl/nn/layer_ops.hpp>
#include <grl/nn/neighbourhood.hpp>
#include <grl/nn/parameter_blocks.hpp>

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace grl {

/// A bound graph-attention layer.
///
/// Parameters (in this order in its block): W, In x (H*C) row-major (the transpose of PyG's
/// lin.weight); a_src, H x C (PyG att_src); a_dst, H x C (att_dst); b, Out values if
/// WithBias. C = Out / Heads under Concat, C = Out under Mean.
///
/// @tparam In, Out  input and output widths, > 0
/// @tparam Heads    number of attention heads, >= 1
/// @tparam Combine  Concat (Out = Heads * C, so Out % Heads == 0) or Mean (Out = C)
/// @tparam Agg      DenseAggregation (per-graph N x N blocks) or SparseAggregation (CSR)
/// @tparam Cap      Trainable (backward, gradient workspaces) or ForwardOnly
template <int In, int Out, int Heads, Activation Act, HeadCombination Combine, BiasPolicy BiasP,
          AggregationPolicy Agg, class Scalar, Capability Cap>
class GraphAttentionLayer {
  static_assert(In > 0, "GraphAttention: input width must be positive");
  static_assert(Out > 0, "GraphAttention: output width must be positive");
  static_assert(Heads > 0, "GraphAttention: Heads must be at least 1");
  static_assert(!std::is_same_v<Combine, Concat> || Out % Heads == 0,
                "GraphAttention: under Concat, Out (the total output width) must be divisible by "
                "Heads (each head outputs Out / Heads columns); use Mean to average full-width heads");

 public:
  static constexpr int input_width = In;
  static constexpr int output_width = Out;
  static constexpr int heads = Heads;
  static constexpr bool concat = std::is_same_v<Combine, Concat>;
  /// Columns per head.
  static constexpr int head_width = concat ? Out / Heads : Out;
  static constexpr int transformed_width = Heads * head_width;
  static constexpr bool has_bias = BiasP::enabled;
  static constexpr bool sparse = std::is_same_v<Agg, SparseAggregation>;
  static_assert(!std::is_same_v<Agg, SelfLoopAggregation>,
                "GraphAttention: SelfLoopAggregation is the GraphConv ablation; use DenseAggregation or SparseAggregation");
  static constexpr std::size_t weight_count = static_cast<std::size_t>(In) * transformed_width;
  static constexpr std::size_t attention_count = static_cast<std::size_t>(Heads) * head_width;
  static constexpr std::size_t offset_src = weight_count;
  static constexpr std::size_t offset_dst = weight_count + attention_count;
  static constexpr std::size_t offset_bias = weight_count + 2 * attention_count;
  static constexpr std::size_t parameter_count = offset_bias + (has_bias ? Out : 0);
  static constexpr const char* kind = "graph_attention";
  /// PyG GATConv's state_dict names.
  static constexpr auto parameter_blocks = [] {
    const std::array<ParameterBlock, 3> common{weight_block("lin.weight", 0, In, transformed_width),
                                               head_vector_block("att_src", offset_src, Heads, head_width),
                                               head_vector_block("att_dst", offset_dst, Heads, head_width)};
    if constexpr (has_bias)
      return std::array{common[0], common[1], common[2], vector_block("bias", offset_bias, Out)};
    else
      return common;
  }();
  using scalar_type = Scalar;
  using capability = Cap;
  using activation = Act;
  using aggregation = Agg;
  using combine = Combine;

  explicit GraphAttentionLayer(int max_rows) : max_rows_(max_rows) {
    if (max_rows < 1)
      throw std::invalid_argument("GraphAttentionLayer: max_rows = " + std::to_string(max_rows) +
                                  ", expected >= 1");
    const std::size_t rows = static_cast<std::size_t>(max_rows);
    xp_.assign(rows * HC, Scalar(0));
    y_.assign(rows * Out, Scalar(0));
    src_.assign(rows * Heads, Scalar(0));
    dst_.assign(rows * Heads, Scalar(0));
    row_max_.assign(rows * Heads, Scalar(0));
    row_inv_.assign(rows * Heads, Scalar(0));
    present_.assign(rows, 0);
    // Dense: R x (nodes of a graph <= max_rows) tiles; CSR: one head's entries of a chunk of rows.
    const std::size_t tile = static_cast<std::size_t>(R) * rows;
    scratch_.assign(sparse ? rows : tile * 2, Scalar(0));
    if constexpr (Cap::trainable) {
      scratch_.resize(sparse ? 2 * rows : tile * 5 + static_cast<std::size_t>(R) * head_width, Scalar(0));
      dz_.assign(y_.size(), Scalar(0));
      if constexpr (!concat) dmean_.assign(y_.size(), Scalar(0));
      dxp_.assign(xp_.size(), Scalar(0));
      dsrc_.assign(src_.size(), Scalar(0));
      ddst_.assign(dst_.size(), Scalar(0));
      dx_.assign(rows * In, Scalar(0));
      wt_.assign(weight_count, Scalar(0));
    }
  }

  /// PyG's reset_parameters: W and the attention vectors Glorot-uniform (a's fans are H and C,
  /// the last two dimensions of PyG's [1, H, C] tensor), b = 0.
  static void init_parameters(Scalar* p, Rng& rng) {
    init_glorot_uniform(p, weight_count, In, HC, rng);
    init_glorot_uniform(p + offset_src, attention_count, Heads, head_width, rng);
    init_glorot_uniform(p + offset_dst, attention_count, Heads, head_width, rng);
    for (std::size_t k = offset_bias; k < parameter_count; ++k) p[k] = Scalar(0);
  }

  /// y (rows x Out) for the graphs of adj; rows must equal adj.rows(). x is kept for backward.
  const Scalar* forward(const Scalar* p, const Scalar* x, int rows, const AdjacencyView<Scalar>& adj) {
    check(rows, adj);
    adj_ = adj;
    x_ = x;
    kernels::gemm<HC>(rows, In, x, In, 1, p, HC, xp_.data(), HC, false);
    for (int i = 0; i < rows; ++i) {
      const Scalar* xi = xp_.data() + static_cast<std::ptrdiff_t>(i) * HC;
      for (int h = 0; h < Heads; ++h) {
        src_[h * ld() + i] = kernels::dot<C>(xi + h * C, p + offset_src + h * C);
        dst_[h * ld() + i] = kernels::dot<C>(xi + h * C, p + offset_dst + h * C);
      }
    }
    // The heads write y directly: Concat side by side, Mean summed with α scaled by 1/H; the
    // bias is the products' initial value.
    attention::Output<Scalar> o;
    o.ld = Out;
    o.head_stride = concat ? C : 0;
    o.scale = concat ? Scalar(1) : Scalar(1) / Scalar(Heads);
    o.bias = has_bias ? p + offset_bias : nullptr;
    const int n = adj.nodes;
    for (int b = 0; b < adj.graphs; ++b) {
      o.out = y_.data() + static_cast<std::ptrdiff_t>(b) * n * Out;
      if constexpr (sparse)
        attention::csr_forward<Heads, C>(adj.csr_block(b), graph(b, n), o, scratch_.data(), max_rows_);
      else
        attention::dense_forward<Heads, C>(adj.dense_block(b), graph(b, n), o, dense_scratch());
    }
    layer_ops::activate<Act>(y_.data(), static_cast<std::ptrdiff_t>(rows) * Out);
    for (int i = 0; i < rows; ++i) {
      present_[i] = row_inv_[i] > Scalar(0);  // head 0's 1/Σ is 0 exactly when N(i) is empty
      if (!present_[i]) std::fill_n(y_.data() + static_cast<std::ptrdiff_t>(i) * Out, Out, Scalar(0));
    }
    return y_.data();
  }

  /// SETS the gradient block g from dL/dy of the last forward; returns dL/dx or nullptr.
  const Scalar* backward(const Scalar* p, Scalar* g, const Scalar* dy, bool need_input_grad = true)
    requires Cap::trainable
  {
    const int rows = adj_.rows();
    // dz over the whole block (vectorised, as in GraphConv), then 0 on the empty rows.
    const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(rows) * Out;
    const Scalar* dz = layer_ops::activation_backward<Act>(y_.data(), dy, dz_.data(), count);
    if (dz != dz_.data()) std::copy_n(dz, count, dz_.data());
    for (int i = 0; i < rows; ++i)
      if (!present_[i]) std::fill_n(dz_.data() + static_cast<std::ptrdiff_t>(i) * Out, Out, Scalar(0));
    if constexpr (has_bias) layer_ops::bias_gradient<Out>(dz_.data(), rows, g + offset_bias);
    attention::Gradients<Scalar> d;
    if constexpr (concat) {
      d.dout = dz_.data();
      d.head_stride = C;
    } else {  // every head receives dz / H
      for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(rows) * Out; ++k)
        dmean_[k] = dz_[k] * (Scalar(1) / Scalar(Heads));
      d.dout = dmean_.data();
      d.head_stride = 0;
    }
    d.ld_dout = Out;
    std::fill_n(dxp_.data(), static_cast<std::ptrdiff_t>(rows) * HC, Scalar(0));
    const int n = adj_.nodes;
    for (int b = 0; b < adj_.graphs; ++b) {
      const std::ptrdiff_t r0 = static_cast<std::ptrdiff_t>(b) * n;
      attention::Gradients<Scalar> db = d;
      db.dout = d.dout + r0 * Out;
      db.dxp = dxp_.data() + r0 * HC;
      db.dsrc = dsrc_.data() + r0;
      db.ddst = ddst_.data() + r0;
      if constexpr (sparse)
        attention::csr_backward<Heads, C>(adj_.csr_block(b), graph(b, n), db, scratch_.data(),
                                          scratch_.data() + max_rows_, max_rows_);
      else
        attention::dense_backward<Heads, C>(adj_.dense_block(b), graph(b, n), db, dense_scratch());
    }
    // The logits' path: t_i = a_dst·X'_i, s_i = a_src·X'_i.
    Scalar* ga_src = g + offset_src;
    Scalar* ga_dst = g + offset_dst;
    std::fill_n(ga_src, 2 * attention_count, Scalar(0));
    for (int i = 0; i < rows; ++i) {
      const Scalar* xi = xp_.data() + static_cast<std::ptrdiff_t>(i) * HC;
      Scalar* dxi = dxp_.data() + static_cast<std::ptrdiff_t>(i) * HC;
      for (int h = 0; h < Heads; ++h) {
        const Scalar ds = dsrc_[h * ld() + i], dt = ddst_[h * ld() + i];
        kernels::axpy<C>(ds, p + offset_src + h * C, dxi + h * C);
        kernels::axpy<C>(dt, p + offset_dst + h * C, dxi + h * C);
        kernels::axpy<C>(ds, xi + h * C, ga_src + h * C);
        kernels::axpy<C>(dt, xi + h * C, ga_dst + h * C);
      }
    }
    kernels::gemm<HC>(In, rows, x_, 1, In, dxp_.data(), HC, g, HC, false);
    if (!need_input_grad) return nullptr;
    layer_ops::transpose<In, HC>(p, wt_.data());
    kernels::gemm<In>(rows, HC, dxp_.data(), HC, 1, wt_.data(), In, dx_.data(), In, false);
    return dx_.data();
  }

  const Scalar* output() const { return y_.data(); }
  /// X·W of the last forward (rows x Heads*C).
  const Scalar* transformed() const { return xp_.data(); }

  std::string describe() const {
    return "GraphAttention " + std::to_string(In) + "x" + std::to_string(Out) + " heads " +
           std::to_string(Heads) + " " + Combine::name + " " + BiasP::name + " " + Act::name + " " +
           Agg::name;
  }

 private:
  static constexpr int C = head_width;
  static constexpr int HC = transformed_width;
  static constexpr int R = neighbourhood::tile_rows<Scalar>;

  std::ptrdiff_t ld() const { return max_rows_; }

  attention::Graph<Scalar> graph(int b, int n) {
    const std::ptrdiff_t r0 = static_cast<std::ptrdiff_t>(b) * n;
    attention::Graph<Scalar> g;
    g.n = n;
    g.xp = xp_.data() + r0 * HC;
    g.src = src_.data() + r0;
    g.dst = dst_.data() + r0;
    g.ld = ld();
    g.row_max = row_max_.data() + r0;
    g.row_inv = row_inv_.data() + r0;
    return g;
  }

  attention::DenseScratch<Scalar> dense_scratch() {
    const std::size_t tile = static_cast<std::size_t>(R) * max_rows_;
    attention::DenseScratch<Scalar> w;
    w.mask = scratch_.data();
    w.p = scratch_.data() + tile;
    if constexpr (Cap::trainable) {
      w.u = scratch_.data() + 2 * tile;
      w.dalpha = scratch_.data() + 3 * tile;
      w.ds = scratch_.data() + 4 * tile;
      w.dout_t = scratch_.data() + 5 * tile;
    }
    return w;
  }

  void check(int rows, const AdjacencyView<Scalar>& adj) const {
    if (rows != adj.rows() || rows > max_rows_)
      throw std::invalid_argument("GraphAttentionLayer::forward: rows = " + std::to_string(rows) +
                                  ", expected graphs * nodes = " + std::to_string(adj.rows()) +
                                  " and <= max_rows = " + std::to_string(max_rows_));
    if (sparse ? !adj.has_csr() : !adj.has_dense())
      throw std::invalid_argument(std::string("GraphAttentionLayer::forward: the adjacency has no ") +
                                  (sparse ? "CSR" : "dense") + " form, which this layer (" + Agg::name +
                                  ") reads: build the GraphBatch with AdjacencyForms::" +
                                  (sparse ? "csr" : "dense") + " or ::both");
  }

  int max_rows_;
  AdjacencyView<Scalar> adj_{};
  const Scalar* x_ = nullptr;
  std::vector<Scalar> xp_, y_, src_, dst_, row_max_, row_inv_, scratch_;
  std::vector<unsigned char> present_;
  std::vector<Scalar> dz_, dmean_, dxp_, dsrc_, ddst_, dx_, wt_;
};

/// GraphAttention specification: Out output columns, Heads heads joined by Combine, then Act.
/// Defaults follow PyG's GATConv (bias on) with grl's ReLU and dense per-graph blocks.
///
/// @tparam Out      total output width; under Concat a multiple of Heads
/// @tparam Heads    attention heads, >= 1
/// @tparam Act      an Activation (ReLU, Identity, ...)
/// @tparam Combine  Concat or Mean (a HeadCombination)
/// @tparam BiasP    WithBias (PyG's default) or NoBias
/// @tparam Agg      DenseAggregation or SparseAggregation (CSR)
template <int Out, int Heads = 1, Activation Act = ReLU, HeadCombination Combine = Concat,
          BiasPolicy BiasP = WithBias, AggregationPolicy Agg = DenseAggregation, int PinnedIn = deduced_width>
struct GraphAttention {
  static_assert(Heads > 0, "GraphAttention: Heads must be at least 1");
  static_assert(!std::is_same_v<Combine, Concat> || Out % Heads == 0,
                "GraphAttention: under Concat, Out (the total output width) must be divisible by "
                "Heads (each head outputs Out / Heads columns); use Mean to average full-width heads");
  static constexpr int output_width = Out;
  static constexpr int input_width = PinnedIn;
  template <int In, class Scalar, Capability Cap>
  using bind = GraphAttentionLayer<In, Out, Heads, Act, Combine, BiasP, Agg, Scalar, Cap>;
  template <int In>
  using from = GraphAttention<Out, Heads, Act, Combine, BiasP, Agg, In>;
};

}  // namespace grl
