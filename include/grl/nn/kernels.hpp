#pragma once
// Small dense and sparse product kernels for the shapes of graph Q-networks (tens of rows,
// widths 1..128). Eigen's general GEMM packs its operands into heap buffers once the
// product is large, which breaks "no allocation after construction" and costs more than
// the arithmetic at these sizes; these kernels use registers only (Eigen packets through
// nn/simd.hpp, so the same code is SSE, AVX or AVX-512 as the build allows).

#include <grl/nn/simd.hpp>

#include <cstddef>
#include <type_traits>

// Packet types (__m512 etc.) as template arguments drop their alignment attributes, which is
// harmless here (loads and stores are unaligned): silence GCC as Eigen does internally.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"
#endif

namespace grl::kernels {

namespace detail {

// The widest packet of S whose size divides W; S itself (size 1) when none does.
template <class S, int W, class P = simd::packet_t<S>>
struct fit_packet {
  using half = simd::half_t<P>;
  static constexpr int size = simd::packet_size<P>;
  using type = std::conditional_t<
      W % size == 0, P,
      typename std::conditional_t<std::is_same_v<half, P>, fit_packet<S, W, S>,
                                  fit_packet<S, W, half>>::type>;
};
template <class S, int W>
struct fit_packet<S, W, S> {
  using type = S;
};

template <class S, int W>
using packet_for = typename fit_packet<S, W>::type;

// R rows x W columns of C from rows m0..m0+R of A; all accumulators stay in registers.
template <int R, int W, class S>
inline void gemm_block(int m0, int T, const S* A, std::ptrdiff_t a_m, std::ptrdiff_t a_t,
                       const S* B, std::ptrdiff_t ldb, S* C, std::ptrdiff_t ldc,
                       bool accumulate, const S* bias) {
  using namespace simd;
  using P = packet_for<S, W>;
  constexpr int ps = simd::packet_size<P>;
  constexpr int V = W / ps;
  P acc[R][V];
  for (int r = 0; r < R; ++r) {
    for (int v = 0; v < V; ++v) {
      if (accumulate)
        acc[r][v] = ploadu<P>(C + (m0 + r) * ldc + v * ps);
      else if (bias)
        acc[r][v] = ploadu<P>(bias + v * ps);
      else
        acc[r][v] = pset1<P>(S(0));
    }
  }
  const S* a_row = A + m0 * a_m;
  for (int t = 0; t < T; ++t) {
    P b[V];
    for (int v = 0; v < V; ++v) b[v] = ploadu<P>(B + t * ldb + v * ps);
    for (int r = 0; r < R; ++r) {
      const P a = pset1<P>(a_row[r * a_m + t * a_t]);
      for (int v = 0; v < V; ++v) acc[r][v] = pmadd(a, b[v], acc[r][v]);
    }
  }
  for (int r = 0; r < R; ++r)
    for (int v = 0; v < V; ++v) pstoreu(C + (m0 + r) * ldc + v * ps, acc[r][v]);
}

}  // namespace detail

/// C[m, 0:W] = init + sum_{t<T} A(m, t) * B[t, 0:W] for m < M, where A(m, t) is
/// A[m*a_m + t*a_t] (a_t = 1: row-major A; a_m = 1: A transposed), B and C row-major with
/// leading dimensions ldb, ldc. init is C itself when accumulate, else bias (length W) or 0.
template <int W, class S>
inline void gemm(int M, int T, const S* A, std::ptrdiff_t a_m, std::ptrdiff_t a_t, const S* B,
                 std::ptrdiff_t ldb, S* C, std::ptrdiff_t ldc, bool accumulate,
                 const S* bias = nullptr) {
  static_assert(W > 0, "kernels::gemm: width W must be positive");
  using P = detail::packet_for<S, W>;
  // Wide rows run as column panels of two full packets: 8 rows x 2 packets of accumulators
  // keep the broadcast/load ratio of the 32-wide case instead of spilling or thinning R.
  constexpr int panel = 2 * simd::packet_size<simd::packet_t<S>>;
  if constexpr (W > panel && W % panel == 0 && simd::packet_size<P> > 1) {
    for (int c = 0; c < W; c += panel)
      gemm<panel>(M, T, A, a_m, a_t, B + c, ldb, C + c, ldc, accumulate, bias ? bias + c : nullptr);
    return;
  }
  constexpr int V = W / simd::packet_size<P>;
  // Enough independent accumulators to hide FMA latency, few enough to stay in registers.
  constexpr int R = V >= 16 ? 1 : (16 / V > 8 ? 8 : 16 / V);
  int m = 0;
  for (; m + R <= M; m += R)
    detail::gemm_block<R, W>(m, T, A, a_m, a_t, B, ldb, C, ldc, accumulate, bias);
  for (; m < M; ++m)
    detail::gemm_block<1, W>(m, T, A, a_m, a_t, B, ldb, C, ldc, accumulate, bias);
}

/// Sparse gather: C[i, 0:W] = sum_{k in row i} val[k] * B[col[k], 0:W] for i < rows (CSR
/// with row_ptr of length rows + 1; B and C row-major, leading dimensions ldb, ldc).
template <int W, class S>
inline void csr_gather(int rows, const int* row_ptr, const int* col, const S* val, const S* B,
                       std::ptrdiff_t ldb, S* C, std::ptrdiff_t ldc) {
  using namespace simd;
  using P = detail::packet_for<S, W>;
  constexpr int ps = simd::packet_size<P>;
  constexpr int V = W / ps;
  for (int i = 0; i < rows; ++i) {
    // Two accumulator sets (even and odd edges) halve the FMA dependency chain.
    P acc0[V], acc1[V];
    for (int v = 0; v < V; ++v) acc0[v] = acc1[v] = pset1<P>(S(0));
    int k = row_ptr[i];
    const int end = row_ptr[i + 1];
    for (; k + 2 <= end; k += 2) {
      const P a0 = pset1<P>(val[k]), a1 = pset1<P>(val[k + 1]);
      const S* b0 = B + col[k] * ldb;
      const S* b1 = B + col[k + 1] * ldb;
      for (int v = 0; v < V; ++v) {
        acc0[v] = pmadd(a0, ploadu<P>(b0 + v * ps), acc0[v]);
        acc1[v] = pmadd(a1, ploadu<P>(b1 + v * ps), acc1[v]);
      }
    }
    if (k < end) {
      const P a0 = pset1<P>(val[k]);
      const S* b0 = B + col[k] * ldb;
      for (int v = 0; v < V; ++v) acc0[v] = pmadd(a0, ploadu<P>(b0 + v * ps), acc0[v]);
    }
    for (int v = 0; v < V; ++v) pstoreu(C + i * ldc + v * ps, padd(acc0[v], acc1[v]));
  }
}

/// Sparse scatter with the transposed matrix: C[col[k], 0:W] += val[k] * B[i, 0:W] for every
/// entry k of row i. C must hold its initial value (usually zero) on entry.
template <int W, class S>
inline void csr_scatter_transposed(int rows, const int* row_ptr, const int* col, const S* val,
                                   const S* B, std::ptrdiff_t ldb, S* C, std::ptrdiff_t ldc) {
  using namespace simd;
  using P = detail::packet_for<S, W>;
  constexpr int ps = simd::packet_size<P>;
  constexpr int V = W / ps;
  for (int i = 0; i < rows; ++i) {
    P b[V];
    for (int v = 0; v < V; ++v) b[v] = ploadu<P>(B + i * ldb + v * ps);
    for (int k = row_ptr[i]; k < row_ptr[i + 1]; ++k) {
      const P a = pset1<P>(val[k]);
      S* c = C + col[k] * ldc;
      for (int v = 0; v < V; ++v) pstoreu(c + v * ps, pmadd(a, b[v], ploadu<P>(c + v * ps)));
    }
  }
}

/// a[0:W] · b[0:W].
template <int W, class S>
inline S dot(const S* a, const S* b) {
  using namespace simd;
  using P = detail::packet_for<S, W>;
  constexpr int ps = simd::packet_size<P>;
  if constexpr (ps == 1) {
    S acc = S(0);
    for (int j = 0; j < W; ++j) acc += a[j] * b[j];
    return acc;
  } else {
    P acc = pmul(ploadu<P>(a), ploadu<P>(b));
    for (int v = 1; v < W / ps; ++v) acc = pmadd(ploadu<P>(a + v * ps), ploadu<P>(b + v * ps), acc);
    return predux(acc);
  }
}

/// y[0:W] += alpha * x[0:W].
template <int W, class S>
inline void axpy(S alpha, const S* x, S* y) {
  using namespace simd;
  using P = detail::packet_for<S, W>;
  constexpr int ps = simd::packet_size<P>;
  const P a = pset1<P>(alpha);
  for (int v = 0; v < W / ps; ++v) pstoreu(y + v * ps, pmadd(a, ploadu<P>(x + v * ps), ploadu<P>(y + v * ps)));
}

/// C[0:M, 0:W] (row-major, ldc) = 0.
template <int W, class S>
inline void set_zero(int M, S* C, std::ptrdiff_t ldc) {
  for (int m = 0; m < M; ++m)
    for (int j = 0; j < W; ++j) C[m * ldc + j] = S(0);
}

}  // namespace grl::kernels

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
