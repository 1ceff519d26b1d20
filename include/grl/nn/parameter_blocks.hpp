#pragma once
// Named parameter blocks. Every layer lists the blocks of its flat parameter span as a
// constexpr table (`parameter_blocks`): the name PyTorch / PyG give the block inside the
// layer ("weight", "bias", "lin.weight", "att_src", "lin_r.weight", "value.weight", ...), where
// it lies in grl's storage and how PyTorch holds it. A network walks the tables of its layers
// (GraphQNetwork::for_each_parameter) and hands out each block with its full name
// ("encoder.0.weight") and a view of its values; the shape signature, the export and the
// checkpoint's layout are all read from that walk.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace grl {

/// How PyTorch holds a block's values relative to grl's row-major storage.
enum class Orientation : std::uint8_t {
  transposed,  ///< a weight: grl's rows x cols (In x Out, y = x·W) is PyTorch's cols x rows (Linear.weight)
  as_stored,   ///< biases and attention vectors: the same values in the same order
};

/// One named block of a layer's flat parameter span: rows x cols values, row r at
/// offset + r * stride. A stride wider than cols is a column slice of a wider matrix (the
/// dueling head's value and advantage streams share one In x (1 + A) matrix).
struct ParameterBlock {
  const char* name = "";  ///< PyTorch / PyG name inside the layer
  std::size_t offset = 0;  ///< first value, in the layer's span
  std::size_t rows = 0, cols = 0, stride = 0;
  Orientation orientation = Orientation::as_stored;
  std::array<std::size_t, 3> torch_shape{};  ///< PyTorch's shape, its first `rank` entries
  std::size_t rank = 0;

  constexpr std::size_t size() const { return rows * cols; }
  /// One past the last value of the layer's span that the block reaches.
  constexpr std::size_t end() const { return rows == 0 ? offset : offset + (rows - 1) * stride + cols; }
  std::vector<std::size_t> shape() const {
    return std::vector<std::size_t>(torch_shape.begin(), torch_shape.begin() + static_cast<std::ptrdiff_t>(rank));
  }
};

/// A weight of grl's In x cols storage (row stride `stride`, default cols): PyTorch's cols x In.
constexpr ParameterBlock weight_block(const char* name, std::size_t offset, std::size_t in, std::size_t cols,
                                      std::size_t stride = 0) {
  return {name, offset, in, cols, stride == 0 ? cols : stride, Orientation::transposed, {cols, in, 0}, 2};
}
/// `count` consecutive values, PyTorch's shape (count): a bias.
constexpr ParameterBlock vector_block(const char* name, std::size_t offset, std::size_t count) {
  return {name, offset, 1, count, count, Orientation::as_stored, {count, 0, 0}, 1};
}
/// heads x width consecutive values, PyTorch's shape (1, heads, width): GATConv's att_src, att_dst.
constexpr ParameterBlock head_vector_block(const char* name, std::size_t offset, std::size_t heads,
                                           std::size_t width) {
  return {name, offset, heads, width, width, Orientation::as_stored, {1, heads, width}, 3};
}

/// W (In x Out, PyTorch's "weight") and, with a bias, b ("bias"): Dense and GraphConv.
template <bool Bias>
constexpr auto linear_blocks(std::size_t in, std::size_t out) {
  if constexpr (Bias)
    return std::array{weight_block("weight", 0, in, out), vector_block("bias", in * out, out)};
  else
    return std::array{weight_block("weight", 0, in, out)};
}

/// Whether `blocks` cover a span of `count` values: each inside it, their sizes adding up to
/// it (blocks do not overlap by construction of the tables; this catches a table that misses
/// or double-counts a block).
template <std::size_t K>
constexpr bool blocks_cover(const std::array<ParameterBlock, K>& blocks, std::size_t count) {
  std::size_t total = 0;
  for (const auto& b : blocks) {
    if (b.end() > count || b.cols > b.stride || b.rows * b.cols == 0) return false;
    total += b.size();
  }
  return total == count;
}

/// A layer whose blocks are named: a constexpr `parameter_blocks` table covering its span.
template <class L>
concept NamedParameterLayer = requires {
  { L::parameter_blocks.size() } -> std::convertible_to<std::size_t>;
} && blocks_cover(L::parameter_blocks, L::parameter_count);

/// One block of a network's parameters as its walk hands it out: the full name, the block's
/// table entry and a view of its values (Scalar const for the const walk).
template <class Scalar>
struct NamedParameter {
  std::string name;           ///< "encoder.0.weight", "graph_conv.att_src", "head.value.bias"
  const ParameterBlock& block;
  std::size_t offset;         ///< its first value in the network's flat parameter vector
  Scalar* data;               ///< that value: element (r, c) of grl's storage at data[r * stride + c]

  Scalar& operator()(std::size_t r, std::size_t c) const { return data[r * block.stride + c]; }
  std::vector<std::size_t> shape() const { return block.shape(); }
  std::size_t size() const { return block.size(); }
  /// The values in PyTorch's order (row-major over shape()).
  std::vector<std::remove_const_t<Scalar>> torch_values() const {
    std::vector<std::remove_const_t<Scalar>> v;
    v.reserve(size());
    if (block.orientation == Orientation::transposed) {
      for (std::size_t c = 0; c < block.cols; ++c)
        for (std::size_t r = 0; r < block.rows; ++r) v.push_back((*this)(r, c));
    } else {
      for (std::size_t r = 0; r < block.rows; ++r)
        for (std::size_t c = 0; c < block.cols; ++c) v.push_back((*this)(r, c));
    }
    return v;
  }
};

/// Where a network's walk finds a layer.
struct LayerSite {
  std::string name;    ///< PyTorch's module name: "encoder.0", "graph_conv", "head"
  const char* block;   ///< the network's block: "encoder", "graph_conv", "graph_fc", "policy", "head"
  std::size_t index;   ///< the layer's place in its block
  std::size_t offset;  ///< its first parameter in the network's flat vector
};

/// One element of a network's shape signature, with the layer it describes ("" for the
/// others): checkpoint errors name the layer whose shape differs.
struct ShapeElement {
  std::string text;   ///< "N=40", "Dense 8x32 bias relu", "Concat 64"
  std::string layer;  ///< "encoder.0", or ""
};

}  // namespace grl
