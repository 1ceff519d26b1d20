#pragma once
// What a graph layer reads: the normalised adjacency of `graphs` graphs with `nodes` node
// slots each, as per-graph blocks (never one (B*N)^2 matrix), in dense and/or CSR form.

#include <grl/graph/csr.hpp>

#include <cstddef>

namespace grl {

/// Non-owning view of per-graph normalised adjacencies. Graph b covers feature rows
/// b*nodes .. b*nodes + nodes - 1. Either form may be absent (null pointers).
template <class Scalar>
struct AdjacencyView {
  int graphs = 0;
  int nodes = 0;
  /// Dense Â of graph b at dense + b*dense_stride: nodes x nodes, column-major.
  const Scalar* dense = nullptr;
  std::ptrdiff_t dense_stride = 0;
  /// CSR Â of graph b: row_ptr + b*row_ptr_stride (nodes + 1 offsets into col/val, local
  /// to the graph), col + b*entry_stride, val + b*entry_stride; columns are local node ids.
  const int* row_ptr = nullptr;
  std::ptrdiff_t row_ptr_stride = 0;
  const int* col = nullptr;
  const Scalar* val = nullptr;
  std::ptrdiff_t entry_stride = 0;

  int rows() const { return graphs * nodes; }
  bool has_dense() const { return dense != nullptr; }
  bool has_csr() const { return row_ptr != nullptr; }

  const Scalar* dense_block(int b) const { return dense + b * dense_stride; }
  CsrView<Scalar> csr_block(int b) const {
    return {nodes, row_ptr + b * row_ptr_stride, col + b * entry_stride,
            val + b * entry_stride};
  }

  /// A single graph held in a CsrMatrix (e.g. a large graph outside any GraphBatch).
  static AdjacencyView from_csr(const CsrMatrix<Scalar>& m) {
    AdjacencyView v;
    v.graphs = 1;
    v.nodes = m.rows();
    v.row_ptr = m.row_ptr().data();
    v.col = m.col().data();
    v.val = m.values().data();
    return v;
  }
  /// A single graph given as a dense column-major n x n matrix.
  static AdjacencyView from_dense(int n, const Scalar* dense) {
    AdjacencyView v;
    v.graphs = 1;
    v.nodes = n;
    v.dense = dense;
    return v;
  }
};

}  // namespace grl
