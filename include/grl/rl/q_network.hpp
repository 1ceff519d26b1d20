#pragma once
// The graph Q-network of the paper (Liu et al., GRL for mixed traffic; docs/architecture.md): node features -> encoder -> [GraphConv -> FC] ++ encoder (skip) -> policy MLP ->
// head, Q rows of non-agent slots set to 0. Every width and layer is a template choice.

#include <grl/graph/batch.hpp>
#include <grl/nn/activation.hpp>
#include <grl/nn/chain.hpp>
#include <grl/nn/concepts.hpp>
#include <grl/nn/dense.hpp>
#include <grl/nn/graph_attention.hpp>
#include <grl/nn/graph_conv.hpp>
#include <grl/nn/graph_sage.hpp>
#include <grl/nn/nearest_concat.hpp>
#include <grl/nn/parameter_blocks.hpp>
#include <grl/nn/parameter_store.hpp>
#include <grl/core/rng.hpp>
#include <grl/rl/heads.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace grl {

/// The paper's reference network (as in its TorchGRL code). Derive from it and
/// override a member to change one block, e.g.
///   struct Wide : ReferenceArchitecture { using policy = Layers<Dense<64>, Dense<64>>; };
struct ReferenceArchitecture {
  /// Per-node feature encoder: F -> 32 -> 32, ReLU.
  using encoder = Layers<Dense<32>, Dense<32>>;
  /// Graph convolution over the encoder output: 32 -> 32, ReLU, no bias (the paper).
  using graph_conv = GraphConv<32, ReLU, NoBias>;
  /// FC after the graph convolution: 32 -> 32, ReLU.
  using graph_fc = Layers<Dense<32>>;
  /// Policy MLP over the concatenation [graph block, encoder] (64): -> 32 -> 32, ReLU.
  using policy = Layers<Dense<32>, Dense<32>>;
};

/// The graph-blind ablation of the reference network: the same blocks and widths, but the
/// graph convolution aggregates each node with itself only (SelfLoopAggregation), so no
/// information flows along the edges. Comparing it with ReferenceArchitecture measures what
/// the graph contributes.
struct SelfLoopArchitecture : ReferenceArchitecture {
  using graph_conv = GraphConv<32, ReLU, NoBias, SelfLoopAggregation>;
};

/// The reference network with graph attention in place of the GCN: four heads of 32 columns
/// each, averaged (PyG's GATConv with concat=False, bias on), ReLU after; everything else as
/// in ReferenceArchitecture, so the block stays 32 wide. Each AV weighs itself and its
/// neighbours by learned scores instead of the fixed 1/sqrt(d_i d_j).
struct GatArchitecture : ReferenceArchitecture {
  using graph_conv = GraphAttention<32, 4, ReLU, Mean>;
};

/// The reference network with GraphSAGE in place of the GCN: 32 -> 32, PyG SAGEConv's
/// defaults (mean over the neighbours, a separate root weight for the node itself, bias),
/// ReLU after.
struct SageArchitecture : ReferenceArchitecture {
  using graph_conv = GraphSage<32>;
};

/// The no-graph baseline with neighbours in view: each node's F features and those of its K
/// nearest neighbours (by distance on feature column Position, NearestConcat) go through the
/// reference encoder, and the graph convolution is the self-loop ablation's, so nothing is
/// aggregated or passed along edges: an MLP over a fixed, distance-ordered neighbour list.
template <int F, int K, int Position>
struct NearestMlpArchitecture : SelfLoopArchitecture {
  using encoder = Layers<NearestConcat<F, K, Position>, Dense<32>, Dense<32>>;
};

template <class T>
concept QNetworkArchitecture = requires {
  typename T::encoder;
  typename T::graph_conv;
  typename T::graph_fc;
  typename T::policy;
} && LayerList<typename T::encoder> && LayerSpec<typename T::graph_conv> &&
    LayerList<typename T::graph_fc> && LayerList<typename T::policy>;

namespace detail {
template <class Arch, int F>
inline constexpr int encoder_width = chain_width<F, typename Arch::encoder>::value;
template <class Arch>
inline constexpr int graph_block_width = chain_width<Arch::graph_conv::output_width, typename Arch::graph_fc>::value;
}  // namespace detail

/// An architecture whose blocks fit together on F input features: the encoder chains from F,
/// the graph conv from the encoder's output, the graph FC from the graph conv's, the policy
/// from [graph block, encoder]; and after the graph conv every layer works per node (rows are
/// independent from there, which is what lets the network compute agent rows only).
template <class Arch, int F>
concept ArchitectureFor =
    QNetworkArchitecture<Arch> && ChainsFrom<typename Arch::encoder, F> &&
    (detail::accepts_width<typename Arch::graph_conv>(detail::encoder_width<Arch, F>)) &&
    ChainsFrom<typename Arch::graph_fc, Arch::graph_conv::output_width> &&
    ChainsFrom<typename Arch::policy, detail::graph_block_width<Arch> + detail::encoder_width<Arch, F>> &&
    PerNodeLayers<typename Arch::graph_fc> && PerNodeLayers<typename Arch::policy>;

/// Q-network over GraphBatch<N, F, Scalar>, A actions per node.
///
/// Parameters are one flat vector in the order encoder, graph conv, graph FC, policy, head,
/// each layer's block laid out by its `parameter_blocks` table; for_each_parameter walks them
/// under PyTorch / PyG names (encoder.0.weight, ..., head.value.bias), and the shape signature,
/// the export (grl-train --export) and the checkpoints follow that walk. forward/backward
/// never allocate. The
/// encoder and graph conv run on every node; the graph FC, policy and head only on agent rows
/// (mask 1), the only rows whose Q is not 0 by definition.
///
/// @tparam Head  PlainHead<A>, DuelingHead<A> or any QHead with num_actions == A
/// @tparam Arch  blocks of the network (ReferenceArchitecture by default)
/// @tparam Cap   Trainable (gradients, backward) or ForwardOnly (see inference_type)
template <int N, int F, int A, class Scalar = float, QHead Head = PlainHead<A>,
          QNetworkArchitecture Arch = ReferenceArchitecture, Capability Cap = Trainable>
  requires(A >= 2) && (Head::num_actions == A) && ArchitectureFor<Arch, F> && (!detail::is_graph_spec<Head>)
class GraphQNetwork : public ParameterStore<Scalar, Cap> {
  using store = ParameterStore<Scalar, Cap>;
  using store::grads_;
  using store::params_;

  using encoder_chain = Chain<F, Scalar, Cap, typename Arch::encoder>;
  static constexpr int encoder_width = encoder_chain::output_width;
  using graph_conv_layer = typename Arch::graph_conv::template bind<encoder_width, Scalar, Cap>;
  using graph_fc_chain = Chain<graph_conv_layer::output_width, Scalar, Cap, typename Arch::graph_fc>;
  static constexpr int graph_width = graph_fc_chain::output_width;
  static constexpr int concat_width = graph_width + encoder_width;
  using policy_chain = Chain<concat_width, Scalar, Cap, typename Arch::policy>;
  static constexpr int policy_width = policy_chain::output_width;
  using head_layer = typename Head::template bind<policy_width, Scalar, Cap>;
  static constexpr int graph_conv_width = graph_conv_layer::output_width;

  static constexpr std::size_t off_graph_conv = encoder_chain::parameter_count;
  static constexpr std::size_t off_graph_fc = off_graph_conv + graph_conv_layer::parameter_count;
  static constexpr std::size_t off_policy = off_graph_fc + graph_fc_chain::parameter_count;
  static constexpr std::size_t off_head = off_policy + policy_chain::parameter_count;

 public:
  static constexpr int num_nodes = N, num_features = F, num_actions = A;
  static constexpr std::size_t parameter_count = off_head + head_layer::parameter_count;
  using scalar_type = Scalar;
  using head_type = Head;
  using architecture = Arch;
  using capability = Cap;
  using batch_type = GraphBatch<N, F, Scalar>;
  /// Q values, row b*N + n for node n of graph b. It always has max_batch*N rows: rows of
  /// masked slots and rows past the last batch are 0.
  using q_matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, A, Eigen::RowMajor>;
  /// The forms of Â the graph layer reads: batches built with only these fill faster.
  static constexpr AdjacencyForms adjacency_forms =
      graph_conv_layer::sparse ? AdjacencyForms::csr : AdjacencyForms::dense;
  /// A batch for this network keeping only the adjacency form it reads.
  static batch_type make_batch(int max_graphs) { return batch_type(max_graphs, adjacency_forms); }
  using trainable_type = GraphQNetwork<N, F, A, Scalar, Head, Arch, Trainable>;
  using inference_type = GraphQNetwork<N, F, A, Scalar, Head, Arch, ForwardOnly>;

  /// Workspaces for up to max_batch graphs; parameters initialised (PyTorch Linear default)
  /// from seed.
  explicit GraphQNetwork(int max_batch, std::uint64_t seed)
      : GraphQNetwork(max_batch, Uninitialised{}) {
    Rng rng(seed);
    encoder_chain::init_parameters(params_.data(), rng);
    graph_conv_layer::init_parameters(params_.data() + off_graph_conv, rng);
    graph_fc_chain::init_parameters(params_.data() + off_graph_fc, rng);
    policy_chain::init_parameters(params_.data() + off_policy, rng);
    head_layer::init_parameters(params_.data() + off_head, rng);
  }

  /// Forward-only twin of a trainable network: copies its parameters (max_batch defaults to
  /// the source's).
  template <class SourceCap>
    requires(!Cap::trainable && SourceCap::trainable)
  explicit GraphQNetwork(const GraphQNetwork<N, F, A, Scalar, Head, Arch, SourceCap>& source,
                         int max_batch = -1)
      : GraphQNetwork(max_batch < 0 ? source.max_batch() : max_batch, Uninitialised{}) {
    this->copy_parameters_from(source.parameters());
  }

  /// Q of every node of the batch's graphs (batch.size() <= max_batch()). The agent rows
  /// (mask 1) are recorded for backward(); the batch itself is not read again.
  const q_matrix& forward(const batch_type& batch) {
    const int rows = batch.rows();
    if (batch.size() > max_batch_)
      throw std::invalid_argument("GraphQNetwork::forward: batch of " + std::to_string(batch.size()) +
                                  " graphs, expected at most max_batch = " + std::to_string(max_batch_));
    rows_ = rows;
    const std::uint8_t* mask = batch.mask_data();
    const AdjacencyView<Scalar> adj = batch.adjacency();
    const Scalar* p = params_.data();
    const Scalar* e = encoder_.forward(p, batch.features_data(), rows, adj);
    const Scalar* gc = graph_conv_.forward(p + off_graph_conv, e, rows, adj);
    // Gather the agent rows: the graph FC, policy and head run on these only.
    int k = 0;
    for (int i = 0; i < rows; ++i) {
      agent_rows_[k] = i;
      k += mask[i] != 0;
    }
    agents_ = k;
    for (int r = 0; r < k; ++r)
      copy_row<graph_conv_width>(gc, agent_rows_[r], gc_agents_.data(), r);
    const Scalar* g = graph_fc_.forward(p + off_graph_fc, gc_agents_.data(), k, adj);
    for (int r = 0; r < k; ++r) {
      Scalar* c = concat_.data() + static_cast<std::ptrdiff_t>(r) * concat_width;
      const Scalar* gr = g + static_cast<std::ptrdiff_t>(r) * graph_width;
      const Scalar* er = e + static_cast<std::ptrdiff_t>(agent_rows_[r]) * encoder_width;
      for (int j = 0; j < graph_width; ++j) c[j] = gr[j];
      for (int j = 0; j < encoder_width; ++j) c[graph_width + j] = er[j];
    }
    const Scalar* h = policy_.forward(p + off_policy, concat_.data(), k, adj);
    const Scalar* q = head_.forward(p + off_head, h, k, adj);
    q_.setZero();
    for (int r = 0; r < k; ++r)
      for (int a = 0; a < A; ++a) q_(agent_rows_[r], a) = q[r * A + a];
    return q_;
  }

  /// Q of the last forward.
  const q_matrix& q_values() const { return q_; }
  /// Rows of the last forward: batch.size() * N.
  int rows() const { return rows_; }
  /// Agent rows (mask 1) of the last forward.
  int agents() const { return agents_; }

  /// dL/dQ for the last forward (dq has at least rows() rows; rows of masked slots are
  /// ignored, so they get zero gradient). SETS gradients() (does not accumulate).
  void backward(const q_matrix& dq)
    requires Cap::trainable
  {
    if (dq.rows() < rows_)
      throw std::invalid_argument("GraphQNetwork::backward: dq has " + std::to_string(dq.rows()) +
                                  " rows, expected at least batch.size() * N = " + std::to_string(rows_));
    const int rows = rows_, k = agents_;
    for (int r = 0; r < k; ++r)
      for (int a = 0; a < A; ++a) dq_agents_[r * A + a] = dq(agent_rows_[r], a);
    const Scalar* p = params_.data();
    Scalar* g = grads_.data();
    const Scalar* dh = head_.backward(p + off_head, g + off_head, dq_agents_.data(), true);
    const Scalar* dc = policy_.backward(p + off_policy, g + off_policy, dh, true);
    for (int r = 0; r < k; ++r)
      copy_row<graph_width>(dc, r, d_graph_.data(), r, concat_width);
    const Scalar* dgc = graph_fc_.backward(p + off_graph_fc, g + off_graph_fc, d_graph_.data(), true);
    // Back to all rows for the graph convolution: non-agent rows get zero gradient.
    std::fill_n(d_gc_.data(), static_cast<std::ptrdiff_t>(rows) * graph_conv_width, Scalar(0));
    for (int r = 0; r < k; ++r)
      copy_row<graph_conv_width>(dgc, r, d_gc_.data(), agent_rows_[r]);
    const Scalar* de_graph = graph_conv_.backward(p + off_graph_conv, g + off_graph_conv, d_gc_.data(), true);
    // The encoder output feeds both the graph block and (agent rows) the skip half of the
    // concatenation.
    std::copy_n(de_graph, static_cast<std::ptrdiff_t>(rows) * encoder_width, d_encoder_.data());
    for (int r = 0; r < k; ++r) {
      const Scalar* c = dc + static_cast<std::ptrdiff_t>(r) * concat_width + graph_width;
      Scalar* de = d_encoder_.data() + static_cast<std::ptrdiff_t>(agent_rows_[r]) * encoder_width;
      for (int j = 0; j < encoder_width; ++j) de[j] += c[j];
    }
    encoder_.backward(p, g, d_encoder_.data(), false);
  }


  int max_batch() const { return max_batch_; }

  /// The layers with parameters in parameter order: f(site, layer), the site naming the layer
  /// as PyTorch's module would ("encoder.0", "graph_conv", "graph_fc.0", "policy.1", "head").
  template <class Fn>
  void for_each_layer(Fn&& f) const {
    auto chain = [&](const char* block, const auto& c, std::size_t base) {
      c.for_each_layer([&](std::size_t i, const auto& layer, std::size_t offset) {
        f(LayerSite{std::string(block) + "." + std::to_string(i), block, i, base + offset}, layer);
      });
    };
    chain("encoder", encoder_, 0);
    f(LayerSite{"graph_conv", "graph_conv", 0, off_graph_conv}, graph_conv_);
    chain("graph_fc", graph_fc_, off_graph_fc);
    chain("policy", policy_, off_policy);
    f(LayerSite{"head", "head", 0, off_head}, head_);
  }

  /// Every named parameter block, in the order of for_each_layer and of each layer's table:
  /// f(NamedParameter<const Scalar>) here, f(NamedParameter<Scalar>) (values writable) on a
  /// non-const network.
  template <class Fn>
  void for_each_parameter(Fn&& f) const {
    walk_parameters(params_.data(), f);
  }
  template <class Fn>
  void for_each_parameter(Fn&& f) {
    walk_parameters(params_.data(), f);
  }

  /// The shape signature's elements: "GraphQNetwork", "N=40", "F=8", "A=3", then each layer's
  /// description (named by its site) with "Concat W" before the policy.
  std::vector<ShapeElement> shape_elements() const {
    std::vector<ShapeElement> e{{"GraphQNetwork", ""},
                                {"N=" + std::to_string(N), ""},
                                {"F=" + std::to_string(F), ""},
                                {"A=" + std::to_string(A), ""}};
    for_each_layer([&](const LayerSite& site, const auto& layer) {
      if (site.block == std::string_view("policy") && site.index == 0)
        e.push_back({"Concat " + std::to_string(concat_width), ""});
      e.push_back({layer.describe(), site.name});
    });
    return e;
  }

  /// Names the shapes, for checkpoints: the elements as
  /// "GraphQNetwork<N=40,F=8,A=3>[Dense 8x32 bias relu|...|Concat 64|...|Dense 32x3 bias identity]".
  std::string shape_signature() const {
    const auto e = shape_elements();
    std::string s = e[0].text + "<" + e[1].text + "," + e[2].text + "," + e[3].text + ">[";
    for (std::size_t i = 4; i < e.size(); ++i) {
      if (i > 4) s += '|';
      s += e[i].text;
    }
    return s + "]";
  }

 private:
  struct Uninitialised {};
  GraphQNetwork(int max_batch, Uninitialised)
      : store(parameter_count),
        max_batch_(check_max_batch(max_batch)),
        encoder_(max_batch * N),
        graph_conv_(max_batch * N),
        graph_fc_(max_batch * N),
        policy_(max_batch * N),
        head_(max_batch * N),
        agent_rows_(static_cast<std::size_t>(max_batch) * N, 0),
        gc_agents_(static_cast<std::size_t>(max_batch) * N * graph_conv_width, Scalar(0)),
        concat_(static_cast<std::size_t>(max_batch) * N * concat_width, Scalar(0)),
        q_(q_matrix::Zero(static_cast<Eigen::Index>(max_batch) * N, A)) {
    if constexpr (Cap::trainable) {
      dq_agents_.assign(static_cast<std::size_t>(max_batch) * N * A, Scalar(0));
      d_gc_.assign(static_cast<std::size_t>(max_batch) * N * graph_conv_width, Scalar(0));
      d_graph_.assign(static_cast<std::size_t>(max_batch) * N * graph_width, Scalar(0));
      d_encoder_.assign(static_cast<std::size_t>(max_batch) * N * encoder_width, Scalar(0));
    }
  }
  template <class S, class Fn>
  void walk_parameters(S* p, Fn& f) const {
    for_each_layer([&]<class L>(const LayerSite& site, const L&) {
      static_assert(NamedParameterLayer<L>,
                    "GraphQNetwork: every layer names its parameter blocks (a constexpr parameter_blocks table "
                    "covering parameter_count, nn/parameter_blocks.hpp)");
      for (const ParameterBlock& b : L::parameter_blocks)
        f(NamedParameter<S>{site.name + "." + b.name, b, site.offset + b.offset, p + site.offset + b.offset});
    });
  }
  // dst row d (leading dimension W) = src row s (leading dimension ld).
  template <int W>
  static void copy_row(const Scalar* src, int s, Scalar* dst, int d, int ld = W) {
    std::copy_n(src + static_cast<std::ptrdiff_t>(s) * ld, W, dst + static_cast<std::ptrdiff_t>(d) * W);
  }
  static int check_max_batch(int b) {
    if (b < 1) throw std::invalid_argument("GraphQNetwork: max_batch = " + std::to_string(b) + ", expected >= 1");
    return b;
  }

  int max_batch_;
  int rows_ = 0;
  int agents_ = 0;
  encoder_chain encoder_;
  graph_conv_layer graph_conv_;
  graph_fc_chain graph_fc_;
  policy_chain policy_;
  head_layer head_;
  std::vector<int> agent_rows_;
  std::vector<Scalar> gc_agents_, concat_, dq_agents_, d_graph_, d_gc_, d_encoder_;
  q_matrix q_;
};

}  // namespace grl
