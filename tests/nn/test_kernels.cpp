// The small product kernels against naive triple loops, over widths that take every packet
// path (full, half, quarter packets and the scalar fallback) and row counts that leave
// remainders after register blocking.

#include <grl/graph/csr.hpp>
#include <grl/nn/kernels.hpp>
#include <grl/core/rng.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

namespace {

template <class S>
std::vector<S> random_values(std::size_t n, std::uint64_t seed) {
  grl::Rng rng(seed);
  std::vector<S> v(n);
  for (auto& x : v) x = static_cast<S>(rng.uniform(-1, 1));
  return v;
}

template <int W, class S>
void check_gemm(int M, int T, bool transposed, bool accumulate, bool with_bias) {
  const auto A = random_values<S>(static_cast<std::size_t>(M) * T + 1, 1);
  const auto B = random_values<S>(static_cast<std::size_t>(T) * W + 1, 2);
  const auto bias = random_values<S>(W, 3);
  auto C = random_values<S>(static_cast<std::size_t>(M) * W + 1, 4);
  std::vector<S> expected(C.size());
  for (int m = 0; m < M; ++m)
    for (int j = 0; j < W; ++j) {
      double s = accumulate ? C[m * W + j] : (with_bias ? bias[j] : 0.0);
      for (int t = 0; t < T; ++t) {
        const double a = transposed ? A[t * M + m] : A[m * T + t];
        s += a * B[t * W + j];
      }
      expected[m * W + j] = static_cast<S>(s);
    }
  if (transposed)
    grl::kernels::gemm<W>(M, T, A.data(), 1, M, B.data(), W, C.data(), W, accumulate,
                          with_bias ? bias.data() : nullptr);
  else
    grl::kernels::gemm<W>(M, T, A.data(), T, 1, B.data(), W, C.data(), W, accumulate,
                          with_bias ? bias.data() : nullptr);
  const double tol = sizeof(S) == 4 ? 1e-5 * T : 1e-13 * T;
  double worst = 0;
  for (int k = 0; k < M * W; ++k) worst = std::max(worst, std::abs(double(C[k]) - double(expected[k])));
  CHECK(worst <= tol);
}

template <int W, class S>
void check_all_gemm() {
  for (int M : {0, 1, 3, 7, 8, 9, 17, 40})
    for (int T : {1, 5, 32})
      for (bool tr : {false, true})
        for (int mode = 0; mode < 3; ++mode) check_gemm<W, S>(M, T, tr, mode == 1, mode == 2);
}

}  // namespace

TEST_CASE_TEMPLATE("gemm matches a naive product for every packet path", S, float, double) {
  check_all_gemm<1, S>();
  check_all_gemm<3, S>();
  check_all_gemm<4, S>();
  check_all_gemm<8, S>();
  check_all_gemm<12, S>();
  check_all_gemm<16, S>();
  check_all_gemm<32, S>();
  check_all_gemm<64, S>();
  check_all_gemm<128, S>();
}

TEST_CASE_TEMPLATE("CSR gather and transposed scatter match dense products", S, float, double) {
  constexpr int W = 8;
  const int n = 13;
  grl::Rng rng(7);
  std::vector<int> rows, cols;
  std::vector<S> vals;
  std::vector<double> dense(n * n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (rng.uniform01() < 0.3 || i == j) {
        rows.push_back(i);
        cols.push_back(j);
        vals.push_back(static_cast<S>(rng.uniform(-1, 1)));
        dense[i * n + j] = vals.back();
      }
  const auto m = grl::CsrMatrix<S>::from_sorted_triplets(n, rows, cols, vals);
  const auto X = random_values<S>(n * W, 9);
  std::vector<S> gathered(n * W), scattered(n * W, S(0));
  grl::kernels::csr_gather<W>(n, m.row_ptr().data(), m.col().data(), m.values().data(), X.data(), W,
                              gathered.data(), W);
  grl::kernels::csr_scatter_transposed<W>(n, m.row_ptr().data(), m.col().data(), m.values().data(),
                                          X.data(), W, scattered.data(), W);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < W; ++j) {
      double g = 0, s = 0;
      for (int k = 0; k < n; ++k) {
        g += dense[i * n + k] * X[k * W + j];
        s += dense[k * n + i] * X[k * W + j];
      }
      CHECK(double(gathered[i * W + j]) == doctest::Approx(g).epsilon(1e-5));
      CHECK(double(scattered[i * W + j]) == doctest::Approx(s).epsilon(1e-5));
    }
}

TEST_CASE("CsrMatrix rejects bad triplets with the offending value") {
  CHECK_THROWS_WITH_AS(grl::CsrMatrix<float>::from_sorted_triplets(3, {0, 5}, {0, 1}, {1.f, 1.f}),
                       doctest::Contains("(5, 1)"), std::out_of_range);
  CHECK_THROWS_WITH_AS(grl::CsrMatrix<float>::from_sorted_triplets(3, {1, 0}, {0, 1}, {1.f, 1.f}),
                       doctest::Contains("row 0 after row 1"), std::invalid_argument);
  CHECK_THROWS_AS(grl::CsrMatrix<float>::from_sorted_triplets(3, {1}, {0, 1}, {1.f}),
                  std::invalid_argument);
}
