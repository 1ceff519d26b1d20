#pragma once
// Compressed sparse rows: the sparse form of a (normalised) adjacency. CsrView is what the
// aggregation kernels read; CsrMatrix owns storage for graphs whose size is known only at
// run time (large benchmark graphs, user graphs outside GraphBatch).

#include <Eigen/Core>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace grl {

/// Non-owning CSR matrix with `rows` rows: entries of row i are k in [row_ptr[i], row_ptr[i+1]),
/// column col[k], value val[k]. Columns index the same graph's nodes (square matrix).
template <class Scalar>
struct CsrView {
  int rows = 0;
  const int* row_ptr = nullptr;
  const int* col = nullptr;
  const Scalar* val = nullptr;

  int nonzeros() const { return rows == 0 ? 0 : row_ptr[rows] - row_ptr[0]; }
};

/// Owning CSR matrix (square, rows x rows).
template <class Scalar>
class CsrMatrix {
 public:
  CsrMatrix() = default;

  /// Builds the matrix from a row-major list of (row, col, value) triplets that is sorted by
  /// row; throws if a row or column is outside [0, n) or the rows are not sorted.
  static CsrMatrix from_sorted_triplets(int n, const std::vector<int>& rows,
                                        const std::vector<int>& cols,
                                        const std::vector<Scalar>& vals) {
    if (n < 0) throw std::invalid_argument("CsrMatrix: n = " + std::to_string(n) + ", expected >= 0");
    if (rows.size() != cols.size() || rows.size() != vals.size())
      throw std::invalid_argument("CsrMatrix: triplet arrays have lengths " +
                                  std::to_string(rows.size()) + ", " + std::to_string(cols.size()) +
                                  ", " + std::to_string(vals.size()) + "; expected equal lengths");
    CsrMatrix m;
    m.n_ = n;
    m.row_ptr_.assign(static_cast<std::size_t>(n) + 1, 0);
    m.col_ = cols;
    m.val_ = vals;
    int prev = 0;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const int r = rows[k], c = cols[k];
      if (r < 0 || r >= n || c < 0 || c >= n)
        throw std::out_of_range("CsrMatrix: triplet " + std::to_string(k) + " is (" +
                                std::to_string(r) + ", " + std::to_string(c) +
                                "), expected indices in [0, " + std::to_string(n) + ")");
      if (r < prev)
        throw std::invalid_argument("CsrMatrix: triplet " + std::to_string(k) + " has row " +
                                    std::to_string(r) + " after row " + std::to_string(prev) +
                                    "; expected rows sorted ascending");
      prev = r;
      ++m.row_ptr_[static_cast<std::size_t>(r) + 1];
    }
    for (int i = 0; i < n; ++i) m.row_ptr_[i + 1] += m.row_ptr_[i];
    return m;
  }

  int rows() const { return n_; }
  int nonzeros() const { return static_cast<int>(col_.size()); }
  CsrView<Scalar> view() const { return {n_, row_ptr_.data(), col_.data(), val_.data()}; }

  const std::vector<int>& row_ptr() const { return row_ptr_; }
  const std::vector<int>& col() const { return col_; }
  const std::vector<Scalar>& values() const { return val_; }
  std::vector<Scalar>& values() { return val_; }

 private:
  int n_ = 0;
  std::vector<int> row_ptr_{0};
  std::vector<int> col_;
  std::vector<Scalar> val_;
};

}  // namespace grl
