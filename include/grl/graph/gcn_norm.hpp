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

/// Writes D^-1/2 of the 0/1 adjacency `adj` (n x n, column-major as in GraphObservation):
/// inv_sqrt_deg[i] = 1/sqrt(sum_j adj(i, j)), or 0 when the row is empty. Throws if an entry
/// is not 0 or 1.
template <class Scalar, class AdjDerived>
void inverse_sqrt_degree(const Eigen::MatrixBase<AdjDerived>& adj, Scalar* inv_sqrt_deg) {
  const int n = static_cast<int>(adj.rows());
  for (int i = 0; i < n; ++i) {
    int deg = 0;
    for (int j = 0; j < n; ++j) {
      const auto a = adj(i, j);
      if (a > 1)
        throw std::invalid_argument("gcn_norm: adjacency(" + std::to_string(i) + ", " +
                                    std::to_string(j) + ") = " + std::to_string(int(a)) +
                                    ", expected 0 or 1");
      deg += a;
    }
    inv_sqrt_deg[i] = deg > 0 ? Scalar(1) / std::sqrt(Scalar(deg)) : Scalar(0);
  }
}

/// Dense Â of one graph into `out` (n x n, row-major, leading dimension n). `scratch` holds n
/// values. No allocation.
template <class Scalar, class AdjDerived>
void gcn_norm_dense(const Eigen::MatrixBase<AdjDerived>& adj, Scalar* scratch, Scalar* out) {
  const int n = static_cast<int>(adj.rows());
  inverse_sqrt_degree(adj, scratch);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      out[i * n + j] = adj(i, j) ? scratch[i] * scratch[j] : Scalar(0);
}

/// CSR Â of one graph: row_ptr (n + 1), col and val (capacity n * n) are written; columns
/// ascending within each row. Returns the number of entries. No allocation.
template <class Scalar, class AdjDerived>
int gcn_norm_csr(const Eigen::MatrixBase<AdjDerived>& adj, Scalar* scratch, int* row_ptr,
                 int* col, Scalar* val) {
  const int n = static_cast<int>(adj.rows());
  inverse_sqrt_degree(adj, scratch);
  int k = 0;
  row_ptr[0] = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (adj(i, j)) {
        col[k] = j;
        val[k] = scratch[i] * scratch[j];
        ++k;
      }
    }
    row_ptr[i + 1] = k;
  }
  return k;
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
