#pragma once
// Q-value heads as policies: PlainHead (one linear layer) and DuelingHead (Wang et al. 2016:
// Q = V + A - mean(A)). A user's own head satisfies QHead: a layer spec whose output width is
// its number of actions.

#include <grl/nn/activation.hpp>
#include <grl/nn/concepts.hpp>
#include <grl/nn/dense.hpp>
#include <grl/nn/parameter_blocks.hpp>

#include <array>
#include <concepts>
#include <cstddef>
#include <string>
#include <vector>

namespace grl {

/// A head: a LayerSpec producing num_actions Q-values per node.
template <class H>
concept QHead = LayerSpec<H> && requires {
  { H::num_actions } -> std::convertible_to<int>;
} && (H::output_width == H::num_actions);

/// Q = x·W + b (a Dense layer with Identity activation): In -> A.
template <int A>
struct PlainHead {
  static_assert(A > 0, "PlainHead: the number of actions must be positive");
  static constexpr int num_actions = A;
  static constexpr int output_width = A;
  static constexpr int input_width = deduced_width;
  template <int In, class Scalar, Capability Cap>
  using bind = DenseLayer<In, A, Identity, WithBias, Scalar, Cap>;
};

/// The bound dueling head. Parameters: W, In x (1 + A) row-major (column 0: the value stream
/// V, columns 1..A: the advantage stream), then b (1 + A).
template <int In, int A, class Scalar, Capability Cap>
class DuelingHeadLayer {
  using streams = DenseLayer<In, 1 + A, Identity, WithBias, Scalar, Cap>;

 public:
  static constexpr int input_width = In;
  static constexpr int output_width = A;
  static constexpr std::size_t parameter_count = streams::parameter_count;
  static constexpr const char* kind = "dueling_head";
  static constexpr bool has_bias = true;
  using activation = Identity;
  /// The two streams as PyTorch's two Linear layers: value (In -> 1), advantage (In -> A),
  /// column slices of W and b.
  static constexpr std::array<ParameterBlock, 4> parameter_blocks{
      weight_block("value.weight", 0, In, 1, 1 + A), vector_block("value.bias", streams::weight_count, 1),
      weight_block("advantage.weight", 1, In, A, 1 + A), vector_block("advantage.bias", streams::weight_count + 1, A)};
  using scalar_type = Scalar;
  using capability = Cap;

  explicit DuelingHeadLayer(int max_rows)
      : streams_(max_rows), q_(static_cast<std::size_t>(max_rows) * A, Scalar(0)) {
    if constexpr (Cap::trainable) dz_.assign(static_cast<std::size_t>(max_rows) * (1 + A), Scalar(0));
  }

  static void init_parameters(Scalar* p, Rng& rng) { streams::init_parameters(p, rng); }

  const Scalar* forward(const Scalar* p, const Scalar* x, int rows,
                        const AdjacencyView<Scalar>& adj = {}) {
    const Scalar* z = streams_.forward(p, x, rows, adj);
    rows_ = rows;
    for (int i = 0; i < rows; ++i) {
      const Scalar* zi = z + static_cast<std::ptrdiff_t>(i) * (1 + A);
      Scalar mean = 0;
      for (int a = 0; a < A; ++a) mean += zi[1 + a];
      mean /= Scalar(A);
      for (int a = 0; a < A; ++a) q_[static_cast<std::size_t>(i) * A + a] = zi[0] + zi[1 + a] - mean;
    }
    return q_.data();
  }

  /// dV = sum_a dQ_a; dA_a = dQ_a - mean(dQ): the Jacobian of the mean-subtracted aggregation.
  const Scalar* backward(const Scalar* p, Scalar* g, const Scalar* dq, bool need_input_grad = true)
    requires Cap::trainable
  {
    for (int i = 0; i < rows_; ++i) {
      const Scalar* dqi = dq + static_cast<std::ptrdiff_t>(i) * A;
      Scalar* dzi = dz_.data() + static_cast<std::ptrdiff_t>(i) * (1 + A);
      Scalar sum = 0;
      for (int a = 0; a < A; ++a) sum += dqi[a];
      dzi[0] = sum;
      for (int a = 0; a < A; ++a) dzi[1 + a] = dqi[a] - sum / Scalar(A);
    }
    return streams_.backward(p, g, dz_.data(), need_input_grad);
  }

  const Scalar* output() const { return q_.data(); }
  /// [V, A_1..A_A] per row of the last forward.
  const Scalar* streams_output() const { return streams_.output(); }

  std::string describe() const {
    return "DuelingHead " + std::to_string(In) + "x(1+" + std::to_string(A) + ")";
  }

 private:
  streams streams_;
  int rows_ = 0;
  std::vector<Scalar> q_, dz_;
};

/// Q = V + A - mean(A) with linear value (In -> 1) and advantage (In -> A) streams.
template <int A>
struct DuelingHead {
  static_assert(A > 0, "DuelingHead: the number of actions must be positive");
  static constexpr int num_actions = A;
  static constexpr int output_width = A;
  static constexpr int input_width = deduced_width;
  template <int In, class Scalar, Capability Cap>
  using bind = DuelingHeadLayer<In, A, Scalar, Cap>;
};

}  // namespace grl
