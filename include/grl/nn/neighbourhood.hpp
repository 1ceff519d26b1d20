#pragma once
// Neighbourhoods for the graph layers that read the adjacency's pattern rather than its
// values (GraphAttention, GraphSage): j is a neighbour of i when entry (i, j) is present.
//
// What the pattern is in each form of an AdjacencyView:
//   - dense: the entries != 0. GraphBatch stores Â = D^-1/2 A D^-1/2, whose entry (i, j) is
//     non-zero exactly when A_ij = 1 and both rows i and j are non-empty; for the symmetric
//     observations grl's environments emit (GraphEnvironment's contract) that is A itself;
//   - CSR: every stored entry (GraphBatch keeps A's pattern there, whatever the value).
// Both give the raw 0/1 adjacency of a GraphObservation, self-loops of present nodes
// included; empty slots have an empty row. Passing the raw A instead of Â gives the same.
//
// Dense blocks are read in tiles of R consecutive rows (R = one packet of the scalar), so a
// tile column is one packet and the column-major block is read contiguously.

#include <grl/graph/csr.hpp>
#include <grl/nn/simd.hpp>

#include <cstddef>

// As in nn/kernels.hpp: packet types as template arguments lose their alignment attributes
// (harmless, loads and stores are unaligned); GCC 12's false "may be used uninitialized" in
// AVX-512 intrinsics (see nn/attention_kernels.hpp).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace grl::neighbourhood {

/// Rows of a dense tile: the size of the widest packet of S (16 floats with AVX-512).
template <class S>
inline constexpr int tile_rows = simd::packet_size<simd::packet_t<S>>;

/// The pattern of rows r0 .. r0 + valid - 1 of a dense column-major n x n block as an R x n
/// column-major 0/1 tile: tile[j*R + r] = 1 when adj(r0 + r, j) != 0 (and, with
/// exclude_self, r0 + r != j); rows r >= valid are 0, so a partial tile needs no special case.
template <int R, class S>
inline void pattern_tile(int n, const S* adj, int r0, int valid, bool exclude_self, S* tile) {
  using namespace simd;
  using P = packet_t<S>;
  static_assert(packet_size<P> == R, "pattern_tile: R must be the packet size");
  const P zero = pset1<P>(S(0)), one = pset1<P>(S(1));
  for (int j = 0; j < n; ++j) {
    const S* a = adj + static_cast<std::ptrdiff_t>(j) * n + r0;
    S* t = tile + static_cast<std::ptrdiff_t>(j) * R;
    if (valid == R) {  // one packet: 1 where the entry is not 0
      pstoreu(t, pandnot(one, pcmp_eq(ploadu<P>(a), zero)));
    } else {
      for (int r = 0; r < valid; ++r) t[r] = a[r] != S(0) ? S(1) : S(0);
      for (int r = valid; r < R; ++r) t[r] = S(0);
    }
  }
  if (exclude_self)
    for (int r = 0; r < valid; ++r) tile[static_cast<std::ptrdiff_t>(r0 + r) * R + r] = S(0);
}

/// Whether row i of a dense column-major n x n block has any entry (a present node).
template <class S>
inline bool dense_row_present(int n, const S* adj, int i) {
  for (int j = 0; j < n; ++j)
    if (adj[static_cast<std::ptrdiff_t>(j) * n + i] != S(0)) return true;
  return false;
}

/// Entries of CSR row i other than the diagonal one(s).
template <class S>
inline int csr_neighbours_excluding_self(const CsrView<S>& a, int i) {
  int d = 0;
  for (int k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) d += a.col[k] != i;
  return d;
}

/// C[i, 0:W] = sum of B[col[k], 0:W] over the entries k of row i (skipping col[k] == i when
/// exclude_self), for every row of a; values are ignored. B and C row-major (ldb, ldc).
template <int W, class S>
inline void csr_pattern_gather(const CsrView<S>& a, bool exclude_self, const S* B, std::ptrdiff_t ldb, S* C,
                               std::ptrdiff_t ldc) {
  for (int i = 0; i < a.rows; ++i) {
    S* c = C + static_cast<std::ptrdiff_t>(i) * ldc;
    for (int w = 0; w < W; ++w) c[w] = S(0);
    for (int k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      const int j = a.col[k];
      if (exclude_self && j == i) continue;
      const S* b = B + static_cast<std::ptrdiff_t>(j) * ldb;
      for (int w = 0; w < W; ++w) c[w] += b[w];
    }
  }
}

/// The transpose of csr_pattern_gather: C[col[k], 0:W] += B[i, 0:W] for the same entries.
/// C must hold its initial value (usually zero) on entry.
template <int W, class S>
inline void csr_pattern_scatter(const CsrView<S>& a, bool exclude_self, const S* B, std::ptrdiff_t ldb, S* C,
                                std::ptrdiff_t ldc) {
  for (int i = 0; i < a.rows; ++i) {
    const S* b = B + static_cast<std::ptrdiff_t>(i) * ldb;
    for (int k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      const int j = a.col[k];
      if (exclude_self && j == i) continue;
      S* c = C + static_cast<std::ptrdiff_t>(j) * ldc;
      for (int w = 0; w < W; ++w) c[w] += b[w];
    }
  }
}

}  // namespace grl::neighbourhood

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
