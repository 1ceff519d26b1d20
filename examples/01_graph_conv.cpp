// Example 01: a graph by hand and one graph-convolution layer.
//
// Teaches: what an observation is (node features, 0/1 adjacency with self-loops, RL mask),
// how GraphBatch normalises it once into Â = D^-1/2 A D^-1/2, and what one GraphConv layer
// computes, y = ReLU(Â·X·W) (the paper's layer: no bias). The program checks Â against
// values worked out by hand and the layer against plain Eigen products, and exits 1 if
// either differs.
//
// The graph: a path 0 - 1 - 2 and an empty slot 3 (no vehicle: zero row, no edges, not even
// a self-loop). Degrees with self-loops: d0 = 2, d1 = 3, d2 = 2, d3 = 0, so
//   Â(0,0) = 1/2, Â(0,1) = 1/sqrt(2*3), Â(1,1) = 1/3, Â(1,2) = 1/sqrt(6), Â(2,2) = 1/2,
// and row 3 is zero (degree 0 gives 0, never 0 * inf = NaN).

#include <grl/grl.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <iostream>

int main() {
  constexpr int N = 4;  // node slots
  constexpr int F = 2;  // features per node
  grl::GraphObservation<N, F> obs;  // everything starts at zero
  obs.features << 1, 0,  //
      0, 1,              //
      1, 1,              //
      0, 0;              // slot 3 is empty
  for (int i = 0; i < 3; ++i) obs.adjacency(i, i) = 1;  // self-loops on present nodes only
  obs.adjacency(0, 1) = obs.adjacency(1, 0) = 1;        // undirected: both directions
  obs.adjacency(1, 2) = obs.adjacency(2, 1) = 1;
  obs.mask << 0, 1, 1, 0;  // which slots are agents (unused by a single layer)

  // A batch of one graph; set_graph computes Â once, every graph layer then reuses it.
  grl::GraphBatch<N, F> batch(1);
  batch.set_graph(0, obs);
  const Eigen::Matrix<float, N, N> a_hat = batch.dense_adjacency(0);

  const Eigen::IOFormat fmt(4, 0, "  ", "\n", "  [", "]");
  std::cout << "A (0/1, self-loops on present nodes):\n" << obs.adjacency.cast<int>().format(fmt)
            << "\n\nA_hat = D^-1/2 A D^-1/2:\n" << a_hat.format(fmt) << "\n\n";

  Eigen::Matrix<float, N, N> by_hand = Eigen::Matrix<float, N, N>::Zero();
  const float s6 = 1.0f / std::sqrt(6.0f);
  by_hand(0, 0) = 0.5f;
  by_hand(1, 1) = 1.0f / 3.0f;
  by_hand(2, 2) = 0.5f;
  by_hand(0, 1) = by_hand(1, 0) = by_hand(1, 2) = by_hand(2, 1) = s6;
  const float a_err = (a_hat - by_hand).cwiseAbs().maxCoeff();

  // One GraphConv layer, F = 2 -> 3 outputs. A spec (GraphConv<3>) leaves the input width to
  // the composition; here we bind it by hand: input width, scalar, capability.
  using Layer = grl::GraphConv<3>::bind<F, float, grl::ForwardOnly>;
  static_assert(Layer::parameter_count == F * 3, "the paper's GraphConv has no bias: W only");
  Layer layer(/*max_rows=*/N);
  // Layers do not own parameters (networks keep one flat vector): W is F x 3, row-major.
  const float w[F * 3] = {1.0f, -1.0f, 0.5f,  //
                          2.0f, 0.0f, -0.5f};
  const float* y = layer.forward(w, batch.features_data(), batch.rows(), batch.adjacency());
  const Eigen::Map<const Eigen::Matrix<float, N, 3, Eigen::RowMajor>> out(y);

  // The same maths with plain Eigen: ReLU(Â X W).
  const Eigen::Map<const Eigen::Matrix<float, F, 3, Eigen::RowMajor>> W(w);
  const Eigen::Matrix<float, N, F> X = obs.features;
  const Eigen::Matrix<float, N, 3> expected = (a_hat * X * W).cwiseMax(0.0f);
  const float y_err = (out - expected).cwiseAbs().maxCoeff();

  std::cout << "X:\n" << X.format(fmt) << "\n\nW:\n" << W.format(fmt)
            << "\n\ny = ReLU(A_hat X W) from " << layer.describe() << ":\n" << out.format(fmt)
            << "\n\n";
  std::printf("max |A_hat - by hand| = %.2g, max |y - Eigen| = %.2g\n", a_err, y_err);
  if (a_err > 1e-6f || y_err > 1e-5f) {
    std::printf("FAILED: expected both below 1e-5\n");
    return 1;
  }
  std::printf("OK: the empty slot 3 has a zero row in A_hat and in y\n");
  return 0;
}
