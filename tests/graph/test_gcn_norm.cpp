// Â = D^-1/2 A D^-1/2 with the observation's self-loops: hand-computed values, empty slots give
// zero rows (never NaN), dense and CSR forms agree, invalid entries are rejected.

#include <grl/graph/gcn_norm.hpp>
#include <grl/graph/observation.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

namespace {
// Path 0-1-2 with self-loops, node 3 present but isolated (self-loop only), slot 4 empty.
Eigen::Matrix<std::uint8_t, 5, 5> example_adjacency() {
  Eigen::Matrix<std::uint8_t, 5, 5> a = Eigen::Matrix<std::uint8_t, 5, 5>::Zero();
  for (int i = 0; i < 4; ++i) a(i, i) = 1;
  a(0, 1) = a(1, 0) = 1;
  a(1, 2) = a(2, 1) = 1;
  return a;
}
}  // namespace

TEST_CASE("gcn_norm_dense on a hand-computed graph with an isolated node and an empty slot") {
  const auto a = example_adjacency();
  double scratch[5], out[25];
  grl::gcn_norm_dense(a, scratch, out);
  const double s6 = std::sqrt(6.0);
  // Degrees 2, 3, 2, 1, 0.
  const double expected[25] = {0.5,    1 / s6,  0,      0, 0,  //
                               1 / s6, 1.0 / 3, 1 / s6, 0, 0,  //
                               0,      1 / s6,  0.5,    0, 0,  //
                               0,      0,       0,      1, 0,  //
                               0,      0,       0,      0, 0};
  for (int k = 0; k < 25; ++k) {
    CHECK(std::isfinite(out[k]));
    CHECK(out[k] == doctest::Approx(expected[k]).epsilon(1e-15));
  }
  CHECK(scratch[4] == 0.0);
}

TEST_CASE("gcn_norm_csr holds the same values as the dense form, columns ascending") {
  const auto a = example_adjacency();
  float scratch[5], dense[25], dense_again[25], val[25];
  int row_ptr[6], col[25];
  grl::gcn_norm_dense(a, scratch, dense);
  const int nnz = grl::gcn_norm_csr(a, scratch, dense_again, row_ptr, col, val);
  CHECK(nnz == 8);  // 4 self-loops + 2 undirected edges
  const int expected_row_ptr[6] = {0, 2, 5, 7, 8, 8};
  for (int i = 0; i < 6; ++i) CHECK(row_ptr[i] == expected_row_ptr[i]);
  for (int i = 0; i < 5; ++i)
    for (int k = row_ptr[i]; k < row_ptr[i + 1]; ++k) {
      CHECK(val[k] == dense[col[k] * 5 + i]);  // dense is column-major
      if (k > row_ptr[i]) CHECK(col[k] > col[k - 1]);
    }
}

TEST_CASE("an all-empty graph normalises to zeros") {
  const Eigen::Matrix<std::uint8_t, 3, 3> a = Eigen::Matrix<std::uint8_t, 3, 3>::Zero();
  double scratch[3], out[9];
  grl::gcn_norm_dense(a, scratch, out);
  for (double v : out) CHECK(v == 0.0);
}

TEST_CASE("gcn_norm rejects entries other than 0 and 1, naming the entry") {
  auto a = example_adjacency();
  a(2, 3) = 2;
  double scratch[5], out[25];
  CHECK_THROWS_WITH_AS(grl::gcn_norm_dense(a, scratch, out),
                       doctest::Contains("adjacency(2, 3) = 2"), std::invalid_argument);
}

TEST_CASE("gcn_norm on a CSR pattern matches the dense normalisation") {
  const auto a = example_adjacency();
  std::vector<int> rows, cols;
  std::vector<double> ones;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      if (a(i, j)) {
        rows.push_back(i);
        cols.push_back(j);
        ones.push_back(1.0);
      }
  const auto norm = grl::gcn_norm(grl::CsrMatrix<double>::from_sorted_triplets(5, rows, cols, ones));
  double scratch[5], dense[25];
  grl::gcn_norm_dense(a, scratch, dense);
  for (int i = 0; i < 5; ++i)
    for (int k = norm.row_ptr()[i]; k < norm.row_ptr()[i + 1]; ++k)
      CHECK(norm.values()[k] == doctest::Approx(dense[norm.col()[k] * 5 + i]).epsilon(1e-15));
}

TEST_CASE("gcn_norm_dense on a runtime-size adjacency equals the fixed-size result") {
  const auto fixed = example_adjacency();
  const Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> dynamic = fixed;
  double s1[5], s2[5], a[25], b[25];
  grl::gcn_norm_dense(fixed, s1, a);
  grl::gcn_norm_dense(dynamic, s2, b);
  for (int k = 0; k < 25; ++k) CHECK(a[k] == b[k]);
  // A block of a larger matrix: columns are contiguous but 5 apart (outer stride 5).
  double s3[3], c[9];
  grl::gcn_norm_dense(fixed.topLeftCorner<3, 3>(), s3, c);
  CHECK(c[0] == doctest::Approx(0.5));        // node 0: degree 2
  CHECK(c[4] == doctest::Approx(1.0 / 3));    // node 1: degree 3
}
