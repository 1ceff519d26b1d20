#pragma once
// Â = D^-1/2 A D^-1/2 (Kipf & Welling 2017; PyG GCNConv semantics): A already holds the
// self-loops of present nodes, so nothing is added here. A node of degree 0 (an empty slot)
// gets a zero row and column, never 0 * inf = NaN.

#include <grl/graph/csr.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace grl {

namespace detail {
[[noreturn]] inline void throw_bad_entry(int i, int j, int value) {
  throw std::invalid_argument("gcn_norm: adjacency(" + std::to_string(i) + ", " + std::to_string(j) +
                              ") = " + std::to_string(value) + ", expected 0 or 1");
}
}  // namespace detail

/// Writes D^-1/2 of the 0/1 adjacency `adj` (n x n, any storage order):
/// inv_sqrt_deg[i] = 1/sqrt(sum_j adj(i, j)), or 0 when the row is empty. Throws if an entry
/// is not 0 or 1.
template <class Scalar, class AdjDerived>
void inverse_sqrt_degree(const Eigen::MatrixBase<AdjDerived>& adj, Scalar* inv_sqrt_deg) {
  const int n = static_cast<int>(adj.rows());
  constexpr int rows = AdjDerived::RowsAtCompileTime;
  constexpr bool contiguous_columns = rows != Eigen::Dynamic &&
                                      (int(AdjDerived::Flags) & Eigen::DirectAccessBit) &&
                                      !(int(AdjDerived::Flags) & Eigen::RowMajorBit) &&
                                      AdjDerived::InnerStrideAtCompileTime == 1;
  bool bad = false;
  if constexpr (contiguous_columns) {
    // Fast path (GraphObservation's adjacency): local accumulators over raw columns, which the
    // compiler vectorises (uint8 reads may alias any store, so it cannot through pointers).
    const std::uint8_t* a = reinterpret_cast<const std::uint8_t*>(adj.derived().data());
    const Eigen::Index ld = adj.derived().outerStride();
    int deg[rows] = {};
    unsigned any_bits = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < rows; ++i) {
        deg[i] += a[j * ld + i];
        any_bits |= a[j * ld + i];
      }
    bad = any_bits > 1;
    if (!bad)
      for (int i = 0; i < n; ++i)
        inv_sqrt_deg[i] = deg[i] > 0 ? Scalar(1) / std::sqrt(Scalar(deg[i])) : Scalar(0);
  } else {
    bad = (adj.array() > 1).any();
    if (!bad)
      for (int i = 0; i < n; ++i) {
        int deg = 0;
        for (int j = 0; j < n; ++j) deg += adj(i, j);
        inv_sqrt_deg[i] = deg > 0 ? Scalar(1) / std::sqrt(Scalar(deg)) : Scalar(0);
      }
  }
  if (bad)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (adj(i, j) > 1) detail::throw_bad_entry(i, j, int(adj(i, j)));
}

/// Dense Â of one graph into `out` (n x n, column-major like the observation's adjacency).
/// `scratch` holds n values (D^-1/2 on return). No allocation for fixed-size adjacencies.
template <class Scalar, class AdjDerived>
void gcn_norm_dense(const Eigen::MatrixBase<AdjDerived>& adj, Scalar* scratch, Scalar* out) {
  const int n = static_cast<int>(adj.rows());
  inverse_sqrt_degree(adj, scratch);
  using Square = Eigen::Matrix<Scalar, AdjDerived::RowsAtCompileTime, AdjDerived::ColsAtCompileTime>;
  using Vector = Eigen::Matrix<Scalar, AdjDerived::RowsAtCompileTime, 1>;
  const Eigen::Map<const Vector> d(scratch, n);
  Eigen::Map<Square>(out, n, n).array() =
      (adj.template cast<Scalar>().array().colwise() * d.array()).rowwise() * d.transpose().array();
}

/// CSR form of a dense column-major Â (n x n): the entries of the 0/1 pattern `adj`, columns
/// ascending within each row; col and val need capacity n * n. Returns the number of entries.
template <class Scalar, class AdjDerived>
int dense_to_csr(const Eigen::MatrixBase<AdjDerived>& adj, const Scalar* dense, int* row_ptr, int* col,
                 Scalar* val) {
  const int n = static_cast<int>(adj.rows());
  int k = 0;
  row_ptr[0] = 0;
  for (int i = 0; i < n; ++i) {
    // Write every candidate, advance only on an edge: no unpredictable branch. k stays below
    // n * n, so the speculative write is in bounds.
    for (int j = 0; j < n; ++j) {
      col[k] = j;
      val[k] = dense[j * n + i];
      k += adj(i, j) != 0;
    }
    row_ptr[i + 1] = k;
  }
  return k;
}

/// CSR Â of one graph: row_ptr (n + 1), col and val (capacity n * n) are written; columns
/// ascending within each row. Returns the number of entries. `dense_scratch` holds n * n
/// values (the dense Â on return), `scratch` n values.
template <class Scalar, class AdjDerived>
int gcn_norm_csr(const Eigen::MatrixBase<AdjDerived>& adj, Scalar* scratch, Scalar* dense_scratch,
                 int* row_ptr, int* col, Scalar* val) {
  gcn_norm_dense(adj, scratch, dense_scratch);
  return dense_to_csr(adj, dense_scratch, row_ptr, col, val);
}

/// Â of an unweighted graph given as a CSR pattern (values ignored; self-loops must be in the
/// pattern already): returns the same pattern with the normalised values.
template <class Scalar>
CsrMatrix<Scalar> gcn_norm(const CsrMatrix<Scalar>& pattern) {
  CsrMatrix<Scalar> out = pattern;
  const auto& rp = pattern.row_ptr();
  const auto& col = pattern.col();
  const int n = pattern.rows();
  std::vector<Scalar> d(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int deg = rp[i + 1] - rp[i];
    d[i] = deg > 0 ? Scalar(1) / std::sqrt(Scalar(deg)) : Scalar(0);
  }
  auto& v = out.values();
  for (int i = 0; i < n; ++i)
    for (int k = rp[i]; k < rp[i + 1]; ++k) v[k] = d[i] * d[col[k]];
  return out;
}

}  // namespace grl
