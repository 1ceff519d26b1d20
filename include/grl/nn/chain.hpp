#pragma once
// Compile-time composition of layers: Layers<Specs...> names a sequence, Chain binds it to an
// input width, deriving each layer's input from the previous output, and runs forward and
// backward over one flat parameter block.

#include <grl/graph/adjacency.hpp>
#include <grl/nn/concepts.hpp>
#include <grl/core/rng.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <tuple>
#include <utility>

namespace grl {

/// A sequence of layer specifications (Dense<32>, GraphConv<32>, ...).
template <LayerSpec... Specs>
struct Layers {
  static constexpr std::size_t size = sizeof...(Specs);
};

namespace detail {

/// The width rule of composition, the one place it is written: a spec accepts input width
/// `in` when it pins none (deduced_width) or pins exactly `in`.
template <class Spec>
constexpr bool accepts_width(int in) {
  return Spec::input_width == deduced_width || Spec::input_width == in;
}

template <int In, class Scalar, class Cap, class... Specs>
struct bind_layers {
  using type = std::tuple<>;
  static constexpr int output_width = In;
};

template <int In, class Scalar, class Cap, class Spec, class... Rest>
struct bind_layers<In, Scalar, Cap, Spec, Rest...> {
  static_assert(accepts_width<Spec>(In),
                "layer composition: a layer's pinned input width differs from the previous "
                "layer's output width");
  using layer = typename Spec::template bind<In, Scalar, Cap>;
  static_assert(BoundLayer<layer>, "layer composition: Spec::bind does not give a layer");
  using next = bind_layers<layer::output_width, Scalar, Cap, Rest...>;
  using type = decltype(std::tuple_cat(std::declval<std::tuple<layer>>(),
                                       std::declval<typename next::type>()));
  static constexpr int output_width = next::output_width;
};

// A graph layer mixes rows through the adjacency (it names its aggregation form).
template <class L>
inline constexpr bool is_graph_layer = requires { typename L::aggregation; };

template <class Tuple>
struct any_graph_layer;
template <class... L>
struct any_graph_layer<std::tuple<L...>> : std::bool_constant<(is_graph_layer<L> || ...)> {};

template <class List>
struct is_layers : std::false_type {};
template <class... Specs>
struct is_layers<Layers<Specs...>> : std::true_type {};

}  // namespace detail

template <class L>
concept LayerList = detail::is_layers<L>::value;

namespace detail {
// The width rule of composition, evaluated without binding any layer, so that a concept
// can report a mismatch at the user's line (bind_layers' static_assert is the backstop).
template <class... Specs>
constexpr bool widths_chain_from(int in) {
  bool ok = true;
  ((ok = ok && accepts_width<Specs>(in), in = Specs::output_width), ...);
  return ok;
}
template <int In, class List>
struct widths_chain : std::false_type {};
template <int In, class... Specs>
struct widths_chain<In, Layers<Specs...>> : std::bool_constant<widths_chain_from<Specs...>(In)> {};

/// The output width of a list's layers chained from In (each spec states its output width).
template <int In, class List>
struct chain_width;
template <int In, class... Specs>
struct chain_width<In, Layers<Specs...>> {
  static constexpr int value = [] {
    int w = In;
    ((w = Specs::output_width), ...);
    return w;
  }();
};
}  // namespace detail

/// Layers whose pinned input widths (Dense<16>::from<64>) each equal the output width of the
/// layer before (the first: In).
template <class List, int In>
concept ChainsFrom = LayerList<List> && detail::widths_chain<In, List>::value;

namespace detail {
template <class Spec>
inline constexpr bool is_graph_spec = is_graph_layer<typename Spec::template bind<1, float, ForwardOnly>>;
template <class List>
struct contains_graph_layer : std::false_type {};
template <class... Specs>
struct contains_graph_layer<Layers<Specs...>> : std::bool_constant<(is_graph_spec<Specs> || ...)> {};
}  // namespace detail

/// Layers that each work on one node at a time (no graph layer among them).
template <class List>
concept PerNodeLayers = LayerList<List> && !detail::contains_graph_layer<List>::value;

template <int In, class Scalar, Capability Cap, LayerList List>
class Chain;

/// The layers of List bound in sequence to input width In. Parameters of layer i are at
/// offset(i) in the chain's flat block (layer order, each layer's own order inside).
template <int In, class Scalar, Capability Cap, LayerSpec... Specs>
class Chain<In, Scalar, Cap, Layers<Specs...>> {
  static_assert(In > 0, "Chain: the input width must be positive");
  static_assert(sizeof...(Specs) > 0, "Chain: at least one layer is needed");
  using binder = detail::bind_layers<In, Scalar, Cap, Specs...>;

 public:
  using layers_tuple = typename binder::type;
  using scalar_type = Scalar;
  using capability = Cap;
  static constexpr int input_width = In;
  static constexpr int output_width = binder::output_width;
  static constexpr std::size_t layer_count = sizeof...(Specs);
  /// Whether a layer mixes rows through the adjacency (otherwise rows are independent).
  static constexpr bool has_graph_layers = detail::any_graph_layer<layers_tuple>::value;

 private:
  template <std::size_t... I>
  static constexpr std::array<std::size_t, layer_count + 1> offsets(std::index_sequence<I...>) {
    std::array<std::size_t, layer_count + 1> o{};
    const std::size_t counts[] = {std::tuple_element_t<I, layers_tuple>::parameter_count...};
    for (std::size_t i = 0; i < layer_count; ++i) o[i + 1] = o[i] + counts[i];
    return o;
  }
  static constexpr auto offsets_ = offsets(std::make_index_sequence<layer_count>{});

 public:
  static constexpr std::size_t parameter_count = offsets_[layer_count];
  static constexpr std::size_t offset(std::size_t i) { return offsets_[i]; }

  explicit Chain(int max_rows) : layers_(make(max_rows, std::make_index_sequence<layer_count>{})) {}

  /// Initialises every layer's block of p (PyTorch Linear default), in layer order.
  static void init_parameters(Scalar* p, Rng& rng) {
    init_each(p, rng, std::make_index_sequence<layer_count>{});
  }

  /// Runs the layers over rows of x; returns the last output (rows x output_width).
  const Scalar* forward(const Scalar* p, const Scalar* x, int rows,
                        const AdjacencyView<Scalar>& adj = {}) {
    return forward_from<0>(p, x, rows, adj);
  }

  /// SETS the chain's gradient block from dL/d(output); returns dL/dx (nullptr when
  /// need_input_grad is false: the first layer then skips its input gradient).
  const Scalar* backward(const Scalar* p, Scalar* g, const Scalar* dy, bool need_input_grad = true)
    requires Cap::trainable
  {
    return backward_from<layer_count - 1>(p, g, dy, need_input_grad);
  }

  const Scalar* output() const { return std::get<layer_count - 1>(layers_).output(); }

  template <std::size_t I>
  auto& layer() {
    return std::get<I>(layers_);
  }
  template <std::size_t I>
  const auto& layer() const {
    return std::get<I>(layers_);
  }

  /// "Dense 8x32 bias relu|Dense 32x32 bias relu".
  std::string describe() const { return describe_each(std::make_index_sequence<layer_count>{}); }

  /// f(i, layer i, offset(i)) for each layer, in order.
  template <class F>
  void for_each_layer(F&& f) const {
    each_layer(f, std::make_index_sequence<layer_count>{});
  }

 private:
  template <std::size_t... I>
  static layers_tuple make(int max_rows, std::index_sequence<I...>) {
    return layers_tuple{std::tuple_element_t<I, layers_tuple>(max_rows)...};
  }
  template <std::size_t... I>
  static void init_each(Scalar* p, Rng& rng, std::index_sequence<I...>) {
    (std::tuple_element_t<I, layers_tuple>::init_parameters(p + offsets_[I], rng), ...);
  }
  template <std::size_t I>
  const Scalar* forward_from(const Scalar* p, const Scalar* x, int rows,
                             const AdjacencyView<Scalar>& adj) {
    const Scalar* y = std::get<I>(layers_).forward(p + offsets_[I], x, rows, adj);
    if constexpr (I + 1 < layer_count)
      return forward_from<I + 1>(p, y, rows, adj);
    else
      return y;
  }
  template <std::size_t I>
  const Scalar* backward_from(const Scalar* p, Scalar* g, const Scalar* dy, bool need_input_grad) {
    const bool need = I > 0 || need_input_grad;
    const Scalar* dx = std::get<I>(layers_).backward(p + offsets_[I], g + offsets_[I], dy, need);
    if constexpr (I > 0)
      return backward_from<I - 1>(p, g, dx, need_input_grad);
    else
      return dx;
  }
  template <class F, std::size_t... I>
  void each_layer(F& f, std::index_sequence<I...>) const {
    (f(I, std::get<I>(layers_), offsets_[I]), ...);
  }
  template <std::size_t... I>
  std::string describe_each(std::index_sequence<I...>) const {
    std::string s;
    // Two appends, not "|" + describe(): g++ 12 misreads that temporary as an overlapping
    // copy (-Wrestrict, GCC bug 105329) where it inlines it.
    ((s += (I == 0 ? "" : "|"), s += std::get<I>(layers_).describe()), ...);
    return s;
  }

  layers_tuple layers_;
};

}  // namespace grl
