#pragma once
// The policy slots of layers and networks: activation, bias, capability (trainable or
// forward-only), aggregation form, head and neighbourhood reductions, GraphSage's root and
// normalisation options, layer specifications and bound layers. Every slot is a
// named type checked by a concept, so a wrong type is reported at the user's line.

#include <grl/graph/adjacency.hpp>

#include <concepts>
#include <cstddef>
#include <string>

namespace grl {

// ---- capability ---------------------------------------------------------------------
/// Layers and networks that keep gradient buffers and offer backward().
struct Trainable {
  static constexpr bool trainable = true;
};
/// Forward-only twins (target networks, inference): no gradient buffers.
struct ForwardOnly {
  static constexpr bool trainable = false;
};
template <class C>
concept Capability = std::same_as<C, Trainable> || std::same_as<C, ForwardOnly>;

// ---- bias ---------------------------------------------------------------------------
struct WithBias {
  static constexpr bool enabled = true;
  static constexpr const char* name = "bias";
};
struct NoBias {
  static constexpr bool enabled = false;
  static constexpr const char* name = "nobias";
};
template <class B>
concept BiasPolicy = std::same_as<B, WithBias> || std::same_as<B, NoBias>;

// ---- graph aggregation form ---------------------------------------------------------
/// The adjacency as dense N x N blocks per graph (GraphConv: Â·X; GraphAttention and
/// GraphSage read its pattern, the entries != 0).
struct DenseAggregation {
  static constexpr const char* name = "dense";
};
/// The adjacency in CSR form (cost proportional to the edges).
struct SparseAggregation {
  static constexpr const char* name = "csr";
};
/// Â replaced by the identity on the nodes present (those with a self-loop, Â_ii != 0): each
/// node sees only itself. The graph-blind ablation of a network; reads the dense form.
struct SelfLoopAggregation {
  static constexpr const char* name = "self_loops";
};
template <class A>
concept AggregationPolicy = std::same_as<A, DenseAggregation> || std::same_as<A, SparseAggregation> ||
                            std::same_as<A, SelfLoopAggregation>;

// ---- reductions: attention heads and neighbourhoods ------------------------------------
/// Attention heads side by side: Heads x (Out / Heads) columns (PyG GATConv concat=True).
struct Concat {
  static constexpr const char* name = "concat";
};
/// The mean: of the attention heads (PyG GATConv concat=False), or of a node's neighbours
/// (PyG SAGEConv aggr="mean").
struct Mean {
  static constexpr const char* name = "mean";
};
/// The sum of a node's neighbours (PyG SAGEConv aggr="add").
struct Sum {
  static constexpr const char* name = "sum";
};
/// How GraphAttention joins its heads.
template <class C>
concept HeadCombination = std::same_as<C, Concat> || std::same_as<C, Mean>;
/// How GraphSage reduces a node's neighbour features.
template <class R>
concept NeighbourReduction = std::same_as<R, Mean> || std::same_as<R, Sum>;

// ---- GraphSage's root term and output normalisation -----------------------------------
/// out += x_i · W_root (PyG SAGEConv root_weight=True).
struct RootWeight {
  static constexpr bool enabled = true;
  static constexpr const char* name = "root";
};
/// Only the neighbour term (root_weight=False).
struct NoRootWeight {
  static constexpr bool enabled = false;
  static constexpr const char* name = "noroot";
};
template <class R>
concept RootPolicy = std::same_as<R, RootWeight> || std::same_as<R, NoRootWeight>;
/// Each output row divided by its L2 norm (PyG SAGEConv normalize=True), before the activation.
struct L2Normalize {
  static constexpr bool enabled = true;
  static constexpr const char* name = "l2norm";
};
struct NoNormalize {
  static constexpr bool enabled = false;
  static constexpr const char* name = "nonorm";
};
template <class N>
concept NormalizePolicy = std::same_as<N, L2Normalize> || std::same_as<N, NoNormalize>;

// ---- activation ---------------------------------------------------------------------
/// An activation is applied elementwise; its derivative must be computable from the
/// output alone, so layers keep only their outputs for backward.
template <class Act>
concept Activation = requires(float yf, double yd) {
  { Act::apply(yf) } -> std::same_as<float>;
  { Act::apply(yd) } -> std::same_as<double>;
  { Act::derivative_from_output(yf) } -> std::same_as<float>;
  { Act::derivative_from_output(yd) } -> std::same_as<double>;
  { Act::name } -> std::convertible_to<const char*>;
  { Act::is_identity } -> std::convertible_to<bool>;
};

// ---- layers -------------------------------------------------------------------------
/// Width a spec leaves to the composition (derived from the previous layer's output).
inline constexpr int deduced_width = -1;

/// A bound layer: widths known, owns its workspaces, parameters live in a flat buffer the
/// network owns (the layer gets a pointer to its block).
template <class L>
concept BoundLayer = requires(L& l, const L& cl, const typename L::scalar_type* p,
                              const typename L::scalar_type* x,
                              const AdjacencyView<typename L::scalar_type>& adj) {
  { L::input_width } -> std::convertible_to<int>;
  { L::output_width } -> std::convertible_to<int>;
  { L::parameter_count } -> std::convertible_to<std::size_t>;
  { l.forward(p, x, 1, adj) } -> std::same_as<const typename L::scalar_type*>;
  { cl.describe() } -> std::convertible_to<std::string>;
};

/// A layer specification: its output width, optionally a pinned input width, and
/// `bind<In, Scalar, Capability>` giving the bound layer. Dense<32> and GraphConv<32> are specs.
template <class S>
concept LayerSpec = requires {
  { S::output_width } -> std::convertible_to<int>;
  { S::input_width } -> std::convertible_to<int>;
  typename S::template bind<1, float, ForwardOnly>;
};

}  // namespace grl
