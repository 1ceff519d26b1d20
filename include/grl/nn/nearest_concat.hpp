#pragma once
// The observation of the no-graph baselines of the field (highway-env's "Kinematics", the
// MARL_CAVs merge): each vehicle sees its own features and those of its K nearest
// neighbours side by side, in order of distance, zero-padded — no message passing, no
// aggregation, an MLP decides from there. As a layer it has no parameters:
//
//   y_i = [ x_i, (x_j1 - x_i, 1), ..., (x_jK - x_i, 1) ]      width In + K (In + 1)
//
// where j1, j2, ... are the neighbours of i in the adjacency (j != i with A_ij != 0: the
// same vehicles a graph layer would hear from), sorted by |x_j[P] - x_i[P]| on the position
// column P (ties by slot), and slots past the neighbours present are all 0 (their presence
// bit too). An empty slot (no self-loop) outputs a zero row and passes no gradient.
// Differences rather than raw values, as highway-env's relative observation: an MLP reads a
// gap directly. It reads the dense form of the adjacency (the pattern: entries != 0).

#include <grl/graph/adjacency.hpp>
#include <grl/nn/concepts.hpp>
#include <grl/nn/parameter_blocks.hpp>
#include <grl/core/rng.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace grl {

/// A bound NearestConcat layer (no parameters).
///
/// @tparam In        input width (the scenario's node features), > Position
/// @tparam K         neighbours concatenated, >= 1
/// @tparam Position  the input column the distance is measured on
template <int In, int K, int Position, class Scalar, Capability Cap>
class NearestConcatLayer {
  static_assert(In > 0, "NearestConcat: input width must be positive");
  static_assert(K >= 1, "NearestConcat: at least one neighbour");
  static_assert(Position >= 0 && Position < In, "NearestConcat: the position column must be an input column");

 public:
  static constexpr int input_width = In;
  static constexpr int slot_width = In + 1;
  static constexpr int output_width = In + K * slot_width;
  static constexpr int neighbours = K;
  static constexpr int position_column = Position;
  static constexpr std::size_t parameter_count = 0;
  static constexpr const char* kind = "nearest_concat";
  static constexpr std::array<ParameterBlock, 0> parameter_blocks{};
  using scalar_type = Scalar;
  using capability = Cap;
  /// It reads the adjacency (so no Chain treats its rows as independent).
  using aggregation = DenseAggregation;

  explicit NearestConcatLayer(int max_rows) : max_rows_(max_rows) {
    if (max_rows < 1)
      throw std::invalid_argument("NearestConcatLayer: max_rows = " + std::to_string(max_rows) +
                                  ", expected >= 1");
    const auto rows = static_cast<std::size_t>(max_rows);
    y_.assign(rows * output_width, Scalar(0));
    chosen_.assign(rows * K, -1);
    order_.assign(rows, 0);
    present_.assign(rows, 0);
    if constexpr (Cap::trainable) dx_.assign(rows * In, Scalar(0));
  }

  static void init_parameters(Scalar*, Rng&) {}

  /// y (rows x output_width) for the graphs of adj; rows must equal adj.rows().
  const Scalar* forward(const Scalar*, const Scalar* x, int rows, const AdjacencyView<Scalar>& adj) {
    if (rows != adj.rows() || rows > max_rows_)
      throw std::invalid_argument("NearestConcatLayer::forward: rows = " + std::to_string(rows) +
                                  ", expected graphs * nodes = " + std::to_string(adj.rows()) +
                                  " and <= max_rows = " + std::to_string(max_rows_));
    if (!adj.has_dense())
      throw std::invalid_argument("NearestConcatLayer::forward: the adjacency has no dense form, which this "
                                  "layer reads: build the GraphBatch with AdjacencyForms::dense or ::both");
    rows_ = rows;
    std::fill_n(y_.data(), static_cast<std::ptrdiff_t>(rows) * output_width, Scalar(0));
    std::fill_n(chosen_.data(), static_cast<std::ptrdiff_t>(rows) * K, -1);
    std::fill_n(present_.data(), rows, std::uint8_t{0});
    const int n = adj.nodes;
    for (int b = 0; b < adj.graphs; ++b) {
      const Scalar* a = adj.dense_block(b);  // column-major: (i, j) at j*n + i
      const int r0 = b * n;
      for (int i = 0; i < n; ++i) {
        if (a[static_cast<std::ptrdiff_t>(i) * n + i] == Scalar(0)) continue;  // empty slot
        present_[static_cast<std::size_t>(r0 + i)] = 1;
        const Scalar* xi = x + static_cast<std::ptrdiff_t>(r0 + i) * In;
        int found = 0;
        for (int j = 0; j < n; ++j)
          if (j != i && a[static_cast<std::ptrdiff_t>(j) * n + i] != Scalar(0)) order_[static_cast<std::size_t>(found++)] = j;
        const Scalar pi = xi[Position];
        auto distance = [&](int j) { return std::abs(x[static_cast<std::ptrdiff_t>(r0 + j) * In + Position] - pi); };
        const int take = std::min(found, K);
        std::partial_sort(order_.begin(), order_.begin() + take, order_.begin() + found, [&](int p, int q) {
          const Scalar dp = distance(p), dq = distance(q);
          return dp < dq || (dp == dq && p < q);
        });
        Scalar* yi = y_.data() + static_cast<std::ptrdiff_t>(r0 + i) * output_width;
        std::copy_n(xi, In, yi);
        for (int s = 0; s < take; ++s) {
          const int j = order_[static_cast<std::size_t>(s)];
          chosen_[static_cast<std::size_t>((r0 + i) * K + s)] = r0 + j;
          const Scalar* xj = x + static_cast<std::ptrdiff_t>(r0 + j) * In;
          Scalar* slot = yi + In + s * slot_width;
          for (int c = 0; c < In; ++c) slot[c] = xj[c] - xi[c];
          slot[In] = Scalar(1);
        }
      }
    }
    return y_.data();
  }

  /// No parameters: g is untouched. Returns dL/dx (rows x In), or nullptr when
  /// need_input_grad is false.
  const Scalar* backward(const Scalar*, Scalar*, const Scalar* dy, bool need_input_grad = true)
    requires Cap::trainable
  {
    if (!need_input_grad) return nullptr;
    const int rows = rows_;
    std::fill_n(dx_.data(), static_cast<std::ptrdiff_t>(rows) * In, Scalar(0));
    for (int i = 0; i < rows; ++i) {
      const Scalar* dyi = dy + static_cast<std::ptrdiff_t>(i) * output_width;
      Scalar* dxi = dx_.data() + static_cast<std::ptrdiff_t>(i) * In;
      if (!present_[static_cast<std::size_t>(i)]) continue;
      for (int c = 0; c < In; ++c) dxi[c] += dyi[c];
      for (int s = 0; s < K; ++s) {
        const int j = chosen_[static_cast<std::size_t>(i * K + s)];
        if (j < 0) break;
        const Scalar* ds = dyi + In + s * slot_width;
        Scalar* dxj = dx_.data() + static_cast<std::ptrdiff_t>(j) * In;
        for (int c = 0; c < In; ++c) {
          dxj[c] += ds[c];
          dxi[c] -= ds[c];
        }
      }
    }
    return dx_.data();
  }

  const Scalar* output() const { return y_.data(); }

  std::string describe() const {
    return "NearestConcat " + std::to_string(In) + "x" + std::to_string(output_width) + " k=" + std::to_string(K) +
           " position=" + std::to_string(Position);
  }

 private:
  int max_rows_;
  int rows_ = 0;
  std::vector<Scalar> y_, dx_;
  std::vector<int> chosen_;  ///< per row, the rows of its K slots (-1: empty)
  std::vector<int> order_;   ///< scratch: the candidates of one row
  std::vector<std::uint8_t> present_;
};

/// NearestConcat specification: K nearest neighbours on column Position of In input
/// features (In is pinned: the output width In + K (In + 1) depends on it).
template <int In, int K, int Position>
struct NearestConcat {
  static constexpr int input_width = In;
  static constexpr int output_width = In + K * (In + 1);
  template <int BoundIn, class Scalar, Capability Cap>
  using bind = NearestConcatLayer<BoundIn, K, Position, Scalar, Cap>;
};

}  // namespace grl
