#pragma once
// Fully-connected layer y = act(x·W + b) on row-major batches (one row per node).

#include <grl/nn/activation.hpp>
#include <grl/nn/concepts.hpp>
#include <grl/nn/init.hpp>
#include <grl/nn/kernels.hpp>
#include <grl/nn/layer_ops.hpp>
#include <grl/nn/parameter_blocks.hpp>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace grl {

/// A bound Dense layer. Parameters (in this order in its block, `parameter_blocks`): W, In x
/// Out row-major (the transpose of PyTorch's Linear.weight), then b (Out) if BiasP is WithBias.
template <int In, int Out, Activation Act, BiasPolicy BiasP, class Scalar, Capability Cap>
class DenseLayer {
  static_assert(In > 0, "Dense: input width must be positive");
  static_assert(Out > 0, "Dense: output width must be positive");

 public:
  static constexpr int input_width = In;
  static constexpr int output_width = Out;
  static constexpr bool has_bias = BiasP::enabled;
  static constexpr std::size_t weight_count = static_cast<std::size_t>(In) * Out;
  static constexpr std::size_t parameter_count = weight_count + (has_bias ? Out : 0);
  static constexpr const char* kind = "dense";
  static constexpr auto parameter_blocks = linear_blocks<has_bias>(In, Out);
  using scalar_type = Scalar;
  using capability = Cap;
  using activation = Act;

  explicit DenseLayer(int max_rows) : max_rows_(max_rows) {
    if (max_rows < 1)
      throw std::invalid_argument("DenseLayer: max_rows = " + std::to_string(max_rows) +
                                  ", expected >= 1");
    y_.assign(static_cast<std::size_t>(max_rows) * Out, Scalar(0));
    if constexpr (Cap::trainable) {
      if constexpr (!Act::is_identity) dz_.assign(y_.size(), Scalar(0));
      dx_.assign(static_cast<std::size_t>(max_rows) * In, Scalar(0));
      wt_.assign(weight_count, Scalar(0));
    }
  }

  static void init_parameters(Scalar* p, Rng& rng) { init_uniform_fan_in(p, parameter_count, In, rng); }

  /// y = act(x·W + b) for rows of x (row-major, rows x In); returns y (rows x Out), valid
  /// until the next forward. Remembers x for backward.
  const Scalar* forward(const Scalar* p, const Scalar* x, int rows,
                        const AdjacencyView<Scalar>& = {}) {
    check_rows(rows);
    x_ = x;
    rows_ = rows;
    kernels::gemm<Out>(rows, In, x, In, 1, p, Out, y_.data(), Out, false,
                       has_bias ? p + weight_count : nullptr);
    layer_ops::activate<Act>(y_.data(), static_cast<std::ptrdiff_t>(rows) * Out);
    return y_.data();
  }

  /// Given dL/dy of the last forward, SETS this layer's gradient block g and returns dL/dx
  /// (rows x In), or nullptr when need_input_grad is false.
  const Scalar* backward(const Scalar* p, Scalar* g, const Scalar* dy, bool need_input_grad = true)
    requires Cap::trainable
  {
    const int rows = rows_;
    const Scalar* dz = layer_ops::activation_backward<Act>(y_.data(), dy, dz_.data(),
                                                          static_cast<std::ptrdiff_t>(rows) * Out);
    // dW = xᵀ·dz: rows of W are the columns of x.
    kernels::gemm<Out>(In, rows, x_, 1, In, dz, Out, g, Out, false);
    if constexpr (has_bias) layer_ops::bias_gradient<Out>(dz, rows, g + weight_count);
    if (!need_input_grad) return nullptr;
    layer_ops::transpose<In, Out>(p, wt_.data());
    kernels::gemm<In>(rows, Out, dz, Out, 1, wt_.data(), In, dx_.data(), In, false);
    return dx_.data();
  }

  const Scalar* output() const { return y_.data(); }
  int max_rows() const { return max_rows_; }

  std::string describe() const {
    return "Dense " + std::to_string(In) + "x" + std::to_string(Out) + " " + BiasP::name + " " +
           Act::name;
  }

 private:
  void check_rows(int rows) const {
    if (rows < 0 || rows > max_rows_)
      throw std::out_of_range("DenseLayer::forward: rows = " + std::to_string(rows) +
                              ", expected 0 <= rows <= max_rows = " + std::to_string(max_rows_));
  }

  int max_rows_;
  int rows_ = 0;
  const Scalar* x_ = nullptr;
  std::vector<Scalar> y_, dz_, dx_, wt_;
};

/// Dense layer specification: Out outputs, activation, bias; the input width comes from the
/// previous layer (or pin it with Dense<...>::from<In>).
template <int Out, Activation Act = ReLU, BiasPolicy BiasP = WithBias, int PinnedIn = deduced_width>
struct Dense {
  static constexpr int output_width = Out;
  static constexpr int input_width = PinnedIn;
  template <int In, class Scalar, Capability Cap>
  using bind = DenseLayer<In, Out, Act, BiasP, Scalar, Cap>;
  /// The same layer with its input width stated (checked against the composition).
  template <int In>
  using from = Dense<Out, Act, BiasP, In>;
};

}  // namespace grl
