#pragma once
// The inner loops of GraphAttention (Veličković et al. 2018, PyG GATConv) for one graph of n
// nodes, H heads of C columns, forward and backward, dense tiles or CSR rows:
//
//   e_ij = LeakyReLU_0.2(t_i + s_j)              for j in N(i) (the adjacency pattern of row i)
//   α_ij = exp(e_ij - m_i) / Σ_k exp(e_ik - m_i), m_i = max_k e_ik
//   out_i = Σ_j α_ij X'_j                          (per head, C columns)
//
// with s_j = a_src·X'_j and t_i = a_dst·X'_i computed by the layer. α is never stored: forward
// keeps m_i and 1/Σ per row and head, and backward recomputes α from them with the same
// operations in the same order (the α forward used, bit for bit, before Mean's 1/H scale
// that forward folds in): FlashAttention's trade of a second softmax for memory. The
// workspaces thus grow with the rows, not with the edges or N². A row without neighbours (an
// empty slot) gets m = 0, 1/Σ = 0, so α = 0 and out = 0: no 0/0.
//
// Backward, for dout_i = dL/dout_i:
//   dα_ij = dout_i·X'_j;  de_ij = α_ij (dα_ij - Σ_k α_ik dα_ik);  du_ij = de_ij·(u_ij > 0 ? 1 : 0.2)
//   dt_i = Σ_j du_ij;  ds_j = Σ_i du_ij;  dX'_j += Σ_i α_ij dout_i
// (the layer adds dt_i a_dst + ds_i a_src to dX'_i and forms the a gradients).

#include <grl/graph/csr.hpp>
#include <grl/nn/kernels.hpp>
#include <grl/nn/neighbourhood.hpp>
#include <grl/nn/simd.hpp>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

// Packet types as template arguments drop their alignment attributes (harmless: every load
// and store is unaligned). GCC 12 also reports a false "may be used uninitialized" inside
// AVX-512 intrinsics (the _mm512_undefined_ps() pass-through operand of _mm512_max_ps etc.,
// which the all-ones mask never reads) wherever Eigen's packet max/min/exp inline here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace grl::attention {

/// LeakyReLU's slope for negative inputs (PyG GATConv's default negative_slope).
inline constexpr double negative_slope = 0.2;

/// One graph's operands. Node i's row of X' is xp + i*(H*C), head h's columns start at h*C;
/// per-node, per-head values (s, t, m, 1/Σ) are head-major: head h's value of node i at
/// [h*ld + i].
template <class S>
struct Graph {
  int n = 0;
  const S* xp = nullptr;   ///< X', n x H*C
  const S* src = nullptr;  ///< s
  const S* dst = nullptr;  ///< t
  std::ptrdiff_t ld = 0;
  S* row_max = nullptr;  ///< m (forward writes it, backward reads it)
  S* row_inv = nullptr;  ///< 1/Σ (0 for a row without neighbours)
};

/// Backward operands: head h's dL/dout_i at dout + i*ld_dout + h*head_stride (stride C for
/// Concat, 0 when all heads share one gradient, as under Mean).
template <class S>
struct Gradients {
  const S* dout = nullptr;
  std::ptrdiff_t ld_dout = 0;
  std::ptrdiff_t head_stride = 0;
  S* dxp = nullptr;   ///< dL/dX' (n x H*C), accumulated into
  S* dsrc = nullptr;  ///< dL/ds, written (head-major, ld of Graph)
  S* ddst = nullptr;  ///< dL/dt, written
};

/// Where forward puts head h's Σ_j α_ij X'_j of node i: out + i*ld + h*head_stride, times
/// `scale`. Heads with their own columns (Concat: stride C) start from their slice of `bias`
/// (or 0); heads sharing columns (stride 0, Mean with scale 1/H) are summed, head 0 starting
/// from `bias`. So the layer gets concat/mean + bias without another pass.
template <class S>
struct Output {
  S* out = nullptr;
  std::ptrdiff_t ld = 0;
  std::ptrdiff_t head_stride = 0;
  S scale = S(1);
  const S* bias = nullptr;

  bool accumulates(int h) const { return head_stride == 0 && h > 0; }
  const S* initial(int h) const { return accumulates(h) || !bias ? nullptr : bias + h * head_stride; }
  S* head(int h, std::ptrdiff_t row) const { return out + row * ld + h * head_stride; }
};

// ---- dense tiles --------------------------------------------------------------------

/// Scratch of the dense kernels (R = tile_rows<S>): R x n tiles (forward uses mask and p,
/// backward all five) and one C x R block.
template <class S>
struct DenseScratch {
  S* mask = nullptr;    ///< the pattern tile
  S* p = nullptr;       ///< α
  S* u = nullptr;       ///< backward: u = t_i + s_j
  S* dalpha = nullptr;  ///< backward: dα
  S* ds = nullptr;      ///< backward: column sums of du, one packet per column
  S* dout_t = nullptr;  ///< backward: the tile's dout transposed (C x R)
};

namespace detail {

// α of tile rows r0.. (head h) into p (R x n, column-major), from the pattern tile; writes the
// rows' m and 1/Σ when `store_stats`, else reads them. Keeps u = t_i + s_j in u_out if given.
template <int R, class S, class P>
inline void tile_softmax(int n, const S* mask, const S* t, const S* s, S* p, S* u_out,
                         S* row_max, S* row_inv, int valid, bool store_stats, S scale = S(1)) {
  using namespace simd;
  const P zero = pset1<P>(S(0)), ninf = pset1<P>(-std::numeric_limits<S>::infinity());
  const P slope = pset1<P>(S(negative_slope));
  S tb[R] = {};
  for (int r = 0; r < valid; ++r) tb[r] = t[r];
  const P tv = ploadu<P>(tb);
  // Masked logits: -inf off the pattern, so they drop out of the max, and exp() turns them
  // into 0 (Eigen's exp saturates; the product with the 0/1 mask makes it exact).
  P mx = ninf;
  for (int j = 0; j < n; ++j) {
    const P u = padd(tv, pset1<P>(s[j]));
    if (u_out) pstoreu(u_out + j * R, u);
    const P e = pselect(pcmp_eq(ploadu<P>(mask + j * R), zero), ninf, pmax(u, pmul(slope, u)));
    pstoreu(p + j * R, e);
    mx = pmax(mx, e);
  }
  P base, inv;
  if (store_stats) {
    base = pselect(pcmp_eq(mx, ninf), zero, mx);  // an empty row: m = 0
  } else {
    S mb[R] = {};
    for (int r = 0; r < valid; ++r) mb[r] = row_max[r];
    base = ploadu<P>(mb);
  }
  P sum = zero;
  for (int j = 0; j < n; ++j) {
    const P q = pmul(pexp(psub(ploadu<P>(p + j * R), base)), ploadu<P>(mask + j * R));
    pstoreu(p + j * R, q);
    sum = padd(sum, q);
  }
  if (store_stats) {
    inv = pselect(pcmp_lt(zero, sum), pdiv(pset1<P>(S(1)), sum), zero);
    S mb[R], ib[R];
    pstoreu(mb, base);
    pstoreu(ib, inv);
    for (int r = 0; r < valid; ++r) {
      row_max[r] = mb[r];
      row_inv[r] = ib[r];
    }
  } else {
    S ib[R] = {};
    for (int r = 0; r < valid; ++r) ib[r] = row_inv[r];
    inv = ploadu<P>(ib);
  }
  inv = pmul(inv, pset1<P>(scale));
  for (int j = 0; j < n; ++j) pstoreu(p + j * R, pmul(ploadu<P>(p + j * R), inv));
}

}  // namespace detail

/// Σ_j α_ij X'_j per head into `o` (rows of this graph), from the dense column-major n x n
/// block adj; writes m and 1/Σ.
template <int H, int C, class S>
void dense_forward(const S* adj, const Graph<S>& g, const Output<S>& o, const DenseScratch<S>& w) {
  using P = simd::packet_t<S>;
  constexpr int R = neighbourhood::tile_rows<S>;
  constexpr int HC = H * C;
  for (int r0 = 0; r0 < g.n; r0 += R) {
    const int valid = std::min(R, g.n - r0);
    neighbourhood::pattern_tile<R>(g.n, adj, r0, valid, false, w.mask);
    for (int h = 0; h < H; ++h) {
      const std::ptrdiff_t hs = h * g.ld;
      detail::tile_softmax<R, S, P>(g.n, w.mask, g.dst + hs + r0, g.src + hs, w.p, nullptr,
                                    g.row_max + hs + r0, g.row_inv + hs + r0, valid, true, o.scale);
      // Rows r0.. of head h = P (valid x n) · X'_h (n x C); P column-major: a_m 1, a_t R.
      kernels::gemm<C>(valid, g.n, w.p, 1, R, g.xp + h * C, HC, o.head(h, r0), o.ld, o.accumulates(h),
                       o.initial(h));
    }
  }
}

/// Backward of dense_forward: dxp += the aggregation and logit terms' X' part, dsrc and ddst set.
/// Heads outer, tiles inner, so that ds_j = Σ_i du_ij sums whole columns in packets across the
/// tiles and is reduced across lanes once per column and head.
template <int H, int C, class S>
void dense_backward(const S* adj, const Graph<S>& g, const Gradients<S>& d, const DenseScratch<S>& w) {
  using namespace simd;
  using P = packet_t<S>;
  constexpr int R = neighbourhood::tile_rows<S>;
  constexpr int HC = H * C;
  const int n = g.n;
  const P zero = pset1<P>(S(0)), one = pset1<P>(S(1)), slope = pset1<P>(S(negative_slope));
  for (int h = 0; h < H; ++h) {
    const std::ptrdiff_t hs = h * g.ld;
    for (int j = 0; j < n; ++j) pstoreu(w.ds + j * R, zero);
    for (int r0 = 0; r0 < n; r0 += R) {
      const int valid = std::min(R, n - r0);
      neighbourhood::pattern_tile<R>(n, adj, r0, valid, false, w.mask);
      S* u = w.u;
      detail::tile_softmax<R, S, P>(n, w.mask, g.dst + hs + r0, g.src + hs, w.p, u, g.row_max + hs + r0,
                                    g.row_inv + hs + r0, valid, false);
      const S* dout = d.dout + static_cast<std::ptrdiff_t>(r0) * d.ld_dout + h * d.head_stride;
      // dout rows transposed (C x R, zero past `valid`), so that dα for the tile is one product.
      for (int c = 0; c < C; ++c)
        for (int r = 0; r < R; ++r) w.dout_t[c * R + r] = r < valid ? dout[r * d.ld_dout + c] : S(0);
      S* da = w.dalpha;  // dα_rj = dout_r · X'_j: X'_h (n x C) · dout_t (C x R), n x R row-major
      kernels::gemm<R>(n, C, g.xp + h * C, HC, 1, w.dout_t, R, da, R, false);
      P c = zero;  // Σ_k α_ik dα_ik per row
      for (int j = 0; j < n; ++j) c = pmadd(ploadu<P>(w.p + j * R), ploadu<P>(da + j * R), c);
      P dt = zero;
      for (int j = 0; j < n; ++j) {
        const P de = pmul(ploadu<P>(w.p + j * R), psub(ploadu<P>(da + j * R), c));
        const P uj = ploadu<P>(u + j * R);
        const P du = pmul(de, pselect(pcmp_lt(zero, uj), one, slope));  // LeakyReLU's slope at u
        dt = padd(dt, du);
        pstoreu(w.ds + j * R, padd(ploadu<P>(w.ds + j * R), du));
      }
      S tb[R];
      pstoreu(tb, dt);
      for (int r = 0; r < valid; ++r) d.ddst[hs + r0 + r] = tb[r];
      // dX'_j += Σ_r α_rj dout_r: Pᵀ (n x valid, a_m R, a_t 1) · dout (valid x C).
      kernels::gemm<C>(n, valid, w.p, R, 1, dout, d.ld_dout, d.dxp + h * C, HC, true);
    }
    for (int j = 0; j < n; ++j) d.dsrc[hs + j] = predux(ploadu<P>(w.ds + j * R));
  }
}

// ---- CSR rows -----------------------------------------------------------------------

namespace detail {

// v[0:len] = exp(v[0:len]) in packets; the tail goes through a padded packet too, so every
// value takes the same path as in the dense kernels.
template <class S>
inline void exp_in_place(S* v, int len) {
  using namespace simd;
  using P = packet_t<S>;
  constexpr int ps = packet_size<P>;
  int k = 0;
  for (; k + ps <= len; k += ps) pstoreu(v + k, pexp(ploadu<P>(v + k)));
  if (k < len) {
    S tail[ps] = {};
    std::copy(v + k, v + len, tail);
    pstoreu(tail, pexp(ploadu<P>(tail)));
    std::copy(tail, tail + (len - k), v + k);
  }
}

// Rows [i0, i1) of a whose entries fit in `cap` scratch values, starting at i0.
template <class S>
inline int csr_chunk_end(const CsrView<S>& a, int i0, int cap) {
  int i1 = i0;
  while (i1 < a.rows && a.row_ptr[i1 + 1] - a.row_ptr[i0] <= cap) ++i1;
  if (i1 == i0)
    throw std::invalid_argument("GraphAttention: CSR row " + std::to_string(i0) + " has " +
                                std::to_string(a.row_ptr[i0 + 1] - a.row_ptr[i0]) +
                                " entries, more than max_rows = " + std::to_string(cap) +
                                " (duplicate columns?)");
  return i1;
}

// α of the entries of rows [i0, i1) for one head into buf (entry k at buf[k - row_ptr[i0]]),
// writing or reading m and 1/Σ; exp runs vectorised over the whole chunk.
template <class S>
inline void csr_softmax(const CsrView<S>& a, int i0, int i1, const S* t, const S* s, S* row_max, S* row_inv,
                        S* buf, bool store_stats, S scale = S(1)) {
  const int k0 = a.row_ptr[i0];
  const S slope = S(negative_slope);
  // Branch-free: the signs of u are random, so a branch would mispredict half the time.
  // Row values are held in locals (buf might alias t or the statistics for the compiler).
  for (int i = i0; i < i1; ++i) {
    const int kb = a.row_ptr[i] - k0, ke = a.row_ptr[i + 1] - k0;
    const int* col = a.col + k0;
    const S ti = t[i];
    S m = -std::numeric_limits<S>::infinity();
    for (int k = kb; k < ke; ++k) {
      const S u = ti + s[col[k]];
      const S e = std::max(u, slope * u);  // LeakyReLU for a slope below 1
      buf[k] = e;
      m = std::max(m, e);
    }
    const S base = store_stats ? (ke > kb ? m : S(0)) : row_max[i];
    if (store_stats) row_max[i] = base;
    for (int k = kb; k < ke; ++k) buf[k] -= base;
  }
  exp_in_place(buf, a.row_ptr[i1] - k0);
  for (int i = i0; i < i1; ++i) {
    const int kb = a.row_ptr[i] - k0, ke = a.row_ptr[i + 1] - k0;
    S inv;
    if (store_stats) {
      S sum = S(0);
      for (int k = kb; k < ke; ++k) sum += buf[k];
      inv = sum > S(0) ? S(1) / sum : S(0);
      row_inv[i] = inv;
    } else {
      inv = row_inv[i];
    }
    inv *= scale;
    for (int k = kb; k < ke; ++k) buf[k] *= inv;
  }
}

// out[0:C] = init + Σ_k w[k] B[col[k], 0:C], init = out itself (accumulate), bias or 0.
template <int C, class S>
inline void gather_row(int deg, const int* col, const S* w, const S* B, std::ptrdiff_t ldb, S* out, bool accumulate,
                       const S* bias) {
  using namespace simd;
  using P = kernels::detail::packet_for<S, C>;
  constexpr int ps = packet_size<P>;
  constexpr int V = C / ps;
  P acc[V];
  for (int v = 0; v < V; ++v)
    acc[v] = accumulate ? ploadu<P>(out + v * ps) : bias ? ploadu<P>(bias + v * ps) : pset1<P>(S(0));
  for (int k = 0; k < deg; ++k) {
    const P a = pset1<P>(w[k]);
    const S* b = B + static_cast<std::ptrdiff_t>(col[k]) * ldb;
    for (int v = 0; v < V; ++v) acc[v] = pmadd(a, ploadu<P>(b + v * ps), acc[v]);
  }
  for (int v = 0; v < V; ++v) pstoreu(out + v * ps, acc[v]);
}

}  // namespace detail

/// CSR form of dense_forward; `buf` holds `cap` values (cap >= the longest row).
template <int H, int C, class S>
void csr_forward(const CsrView<S>& a, const Graph<S>& g, const Output<S>& o, S* buf, int cap) {
  constexpr int HC = H * C;
  for (int h = 0; h < H; ++h) {
    const std::ptrdiff_t hs = h * g.ld;
    for (int i0 = 0; i0 < a.rows;) {
      const int i1 = detail::csr_chunk_end(a, i0, cap);
      detail::csr_softmax(a, i0, i1, g.dst + hs, g.src + hs, g.row_max + hs, g.row_inv + hs, buf, true, o.scale);
      const int k0 = a.row_ptr[i0];
      for (int i = i0; i < i1; ++i)
        detail::gather_row<C>(a.row_ptr[i + 1] - a.row_ptr[i], a.col + a.row_ptr[i], buf + (a.row_ptr[i] - k0),
                              g.xp + h * C, HC, o.head(h, i), o.accumulates(h), o.initial(h));
      i0 = i1;
    }
  }
}

/// CSR form of dense_backward; `buf` and `dalpha` hold `cap` values each.
template <int H, int C, class S>
void csr_backward(const CsrView<S>& a, const Graph<S>& g, const Gradients<S>& d, S* buf, S* dalpha, int cap) {
  constexpr int HC = H * C;
  const S slope = S(negative_slope);
  for (int h = 0; h < H; ++h) {
    const std::ptrdiff_t hs = h * g.ld;
    const S* t = g.dst + hs;
    const S* s = g.src + hs;
    std::fill_n(d.dsrc + hs, a.rows, S(0));
    for (int i0 = 0; i0 < a.rows;) {
      const int i1 = detail::csr_chunk_end(a, i0, cap);
      detail::csr_softmax(a, i0, i1, t, s, g.row_max + hs, g.row_inv + hs, buf, false);
      const int k0 = a.row_ptr[i0];
      for (int i = i0; i < i1; ++i) {
        const S* dout = d.dout + static_cast<std::ptrdiff_t>(i) * d.ld_dout + h * d.head_stride;
        S c = S(0);  // Σ_k α_ik dα_ik
        for (int k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
          const S* xj = g.xp + static_cast<std::ptrdiff_t>(a.col[k]) * HC + h * C;
          dalpha[k - k0] = kernels::dot<C>(dout, xj);
          c += buf[k - k0] * dalpha[k - k0];
        }
        S dt = S(0);
        for (int k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
          const int j = a.col[k];
          const S alpha = buf[k - k0];
          const S u = t[i] + s[j];
          const S du = alpha * (dalpha[k - k0] - c) * (S(u > S(0)) * (S(1) - slope) + slope);  // no branch
          dt += du;
          d.dsrc[hs + j] += du;
          kernels::axpy<C>(alpha, dout, d.dxp + static_cast<std::ptrdiff_t>(j) * HC + h * C);
        }
        d.ddst[hs + i] = dt;
      }
      i0 = i1;
    }
  }
}

}  // namespace grl::attention

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
