#pragma once
// A batch of B graph observations padded to N node slots, laid out for the network: node
// features stacked row-major (row b*N + n), the RL-filter mask per row, and the normalised
// adjacency Â of each graph computed once in set_graph, dense and CSR.

#include <grl/graph/adjacency.hpp>
#include <grl/graph/gcn_norm.hpp>
#include <grl/graph/observation.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <stdexcept>
#include <string>

namespace grl {

/// Which forms of Â a GraphBatch keeps. Building the CSR form costs more than the dense one
/// (about 1.3 vs 0.5 us at N = 40), so only dense is kept unless asked: layers with
/// SparseAggregation need `csr` or `both` (GraphQNetwork::make_batch picks the right one).
enum class AdjacencyForms { dense, csr, both };

/// Up to `max_graphs` graphs of N slots and F features. All storage is allocated by the
/// constructor; resize and set_graph never allocate.
///
/// Memory per graph: N*F + N*N (dense Â) + N*N (CSR values) scalars, N*N + N + 1 ints, N bytes.
template <int N, int F, class Scalar = float>
class GraphBatch {
  static_assert(N > 0, "GraphBatch: N (node slots) must be positive");
  static_assert(F > 0, "GraphBatch: F (features per node) must be positive");

 public:
  static constexpr int num_nodes = N;
  static constexpr int num_features = F;
  using scalar_type = Scalar;
  using observation_type = GraphObservation<N, F, Scalar>;
  using features_map = Eigen::Map<Eigen::Matrix<Scalar, Eigen::Dynamic, F, Eigen::RowMajor>>;
  using const_features_map =
      Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, F, Eigen::RowMajor>>;
  using const_mask_map = Eigen::Map<const Eigen::Array<std::uint8_t, Eigen::Dynamic, 1>>;
  using const_dense_map = Eigen::Map<const Eigen::Matrix<Scalar, N, N>>;

  /// A batch of max_graphs empty graphs (size() == max_graphs) keeping the given forms of Â.
  explicit GraphBatch(int max_graphs, AdjacencyForms forms = AdjacencyForms::dense)
      : max_(max_graphs), size_(max_graphs),
        dense_on_(forms != AdjacencyForms::csr), csr_on_(forms != AdjacencyForms::dense) {
    if (max_graphs < 1)
      throw std::invalid_argument("GraphBatch: max_graphs = " + std::to_string(max_graphs) +
                                  ", expected >= 1");
    features_.setZero(rows_of(max_), F);
    mask_.setZero(rows_of(max_));
    // The dense block doubles as scratch for the CSR values, so it always exists.
    dense_.setZero(static_cast<Eigen::Index>(max_) * N * N);
    if (csr_on_) {
      csr_val_.setZero(static_cast<Eigen::Index>(max_) * N * N);
      csr_col_.setZero(static_cast<Eigen::Index>(max_) * N * N);
      csr_row_ptr_.setZero(static_cast<Eigen::Index>(max_) * (N + 1));
    }
  }

  AdjacencyForms forms() const {
    return dense_on_ ? (csr_on_ ? AdjacencyForms::both : AdjacencyForms::dense) : AdjacencyForms::csr;
  }

  int max_graphs() const { return max_; }
  int size() const { return size_; }
  /// Feature rows in use: size() * N.
  int rows() const { return size_ * N; }

  /// Uses the first b graphs (1 <= b <= max_graphs()); graphs keep their contents.
  void resize(int b) {
    if (b < 1 || b > max_)
      throw std::out_of_range("GraphBatch::resize: b = " + std::to_string(b) +
                              ", expected 1 <= b <= max_graphs = " + std::to_string(max_));
    size_ = b;
  }

  /// Copies graph i (0 <= i < size()) from an observation and computes its Â.
  void set_graph(int i, const observation_type& obs) {
    check_graph(i, "set_graph");
    features_.middleRows(static_cast<Eigen::Index>(i) * N, N) = obs.features;
    mask_.segment(static_cast<Eigen::Index>(i) * N, N) = obs.mask;
    Scalar inv_sqrt_deg[N];
    Scalar* dense = dense_.data() + dense_offset(i);
    gcn_norm_dense(obs.adjacency, inv_sqrt_deg, dense);
    if (csr_on_)
      dense_to_csr(obs.adjacency, dense, csr_row_ptr_.data() + row_ptr_offset(i),
                 csr_col_.data() + dense_offset(i), csr_val_.data() + dense_offset(i));
  }

  /// Node features of the graphs in use, rows b*N + n.
  const_features_map features() const { return {features_.data(), rows(), F}; }
  /// Writable features (e.g. for perturbation in tests); Â is not affected.
  features_map features() { return {features_.data(), rows(), F}; }
  const Scalar* features_data() const { return features_.data(); }

  /// RL-filter mask of the rows in use (1: an agent that acts and learns).
  const_mask_map mask() const { return {mask_.data(), rows()}; }
  std::uint8_t mask(int row) const { return mask_[row]; }
  const std::uint8_t* mask_data() const { return mask_.data(); }

  /// Dense Â of graph i (N x N, column-major).
  const_dense_map dense_adjacency(int i) const {
    check_graph(i, "dense_adjacency");
    check_form(dense_on_, "dense_adjacency", "dense");
    return const_dense_map(dense_.data() + dense_offset(i));
  }
  /// CSR Â of graph i (columns local to the graph).
  CsrView<Scalar> csr_adjacency(int i) const {
    check_graph(i, "csr_adjacency");
    check_form(csr_on_, "csr_adjacency", "csr");
    return adjacency().csr_block(i);
  }
  /// The kept forms of every graph in use, for graph layers (a missing form is null).
  AdjacencyView<Scalar> adjacency() const {
    AdjacencyView<Scalar> v;
    v.graphs = size_;
    v.nodes = N;
    v.dense = dense_on_ ? dense_.data() : nullptr;
    v.dense_stride = static_cast<std::ptrdiff_t>(N) * N;
    if (csr_on_) {
      v.row_ptr = csr_row_ptr_.data();
      v.row_ptr_stride = N + 1;
      v.col = csr_col_.data();
      v.val = csr_val_.data();
    }
    v.entry_stride = static_cast<std::ptrdiff_t>(N) * N;
    return v;
  }

 private:
  static Eigen::Index rows_of(int graphs) { return static_cast<Eigen::Index>(graphs) * N; }
  static std::ptrdiff_t dense_offset(int i) { return static_cast<std::ptrdiff_t>(i) * N * N; }
  static std::ptrdiff_t row_ptr_offset(int i) { return static_cast<std::ptrdiff_t>(i) * (N + 1); }
  void check_graph(int i, const char* what) const {
    if (i < 0 || i >= size_)
      throw std::out_of_range(std::string("GraphBatch::") + what + ": graph " +
                              std::to_string(i) + ", expected 0 <= i < size() = " +
                              std::to_string(size_));
  }

  static void check_form(bool on, const char* what, const char* form) {
    if (!on)
      throw std::logic_error(std::string("GraphBatch::") + what + ": this batch keeps no " + form +
                             " form of Â (see AdjacencyForms at construction)");
  }

  int max_;
  int size_;
  bool dense_on_;
  bool csr_on_;
  Eigen::Matrix<Scalar, Eigen::Dynamic, F, Eigen::RowMajor> features_;
  Eigen::Array<std::uint8_t, Eigen::Dynamic, 1> mask_;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> dense_;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> csr_val_;
  Eigen::Matrix<int, Eigen::Dynamic, 1> csr_col_;
  Eigen::Matrix<int, Eigen::Dynamic, 1> csr_row_ptr_;
};

}  // namespace grl
