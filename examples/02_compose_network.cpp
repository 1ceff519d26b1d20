// Example 02: compose your own Q-network at compile time.
//
// Teaches: layers are specifications (Dense<32>, GraphConv<16>) that say only their output
// width; the composition derives each input width from the previous layer's output and
// checks pinned widths at compile time. Two ways to build a network:
//   1. grl::Network<In, grl::Layers<...>>: any sequence of layers, one flat parameter vector;
//   2. grl::GraphQNetwork<N, F, A, Scalar, Head, Arch>: the paper's graph Q-network, whose
//      blocks (encoder, graph conv, graph FC, policy MLP) come from an architecture struct
//      that you derive from ReferenceArchitecture, overriding only what you change.
// The program prints each network's layers and parameter count and checks them (exit 1).
//
// Pinning a width that does not match is a compile error at your line. Build this file
// with -DGRL_EXAMPLE_SHOW_MISMATCH to see it; g++ 12.2 starts with (types shortened here;
// library line numbers move as the headers change):
//
//   examples/02_compose_network.cpp:46:85: error: template constraint failure for
//       'template<int In, class List, class Scalar> requires (LayerList<List>) &&
//       (ChainsFrom<List, In>) using Network = grl::BasicNetwork<In, List, Scalar, ...>'
//      46 | using Broken = grl::Network<8, grl::Layers<grl::Dense<32>, grl::Dense<16>::from<64>>>;
//   examples/02_compose_network.cpp:46:85: note: constraints not satisfied
//   include/grl/nn/chain.hpp:84:73: note: the expression 'grl::detail::widths_chain<In, List>
//       ::value [with In = 8; List = grl::Layers<grl::Dense<32, ...>, grl::Dense<16, ..., 64>>]'
//       evaluated to 'false'
//
// The concept grl::ChainsFrom<List, In> is checked where you name the network, so the first
// error is your line; the note names the layers (the 64 is the pinned width, while the
// previous layer outputs 32). tests/nn/compile_fail_width_mismatch.cpp keeps this in place.

#include <grl/grl.hpp>

#include <cstdio>
#include <string>

namespace {

// 1. A plain sequence: per-node MLP, one graph convolution, a linear read-out. Dense<...>::from
// pins an input width: the compiler checks it against the previous layer.
using MyLayers = grl::Layers<grl::Dense<32>,                              // 8 -> 32
                             grl::GraphConv<16, grl::ReLU, grl::WithBias>,  // 32 -> 16 (PyG-like)
                             grl::Dense<4, grl::Identity>::from<16>>;      // 16 -> 4, pinned
using MyNet = grl::Network<8, MyLayers>;
static_assert(MyNet::output_width == 4);

#ifdef GRL_EXAMPLE_SHOW_MISMATCH
// Dense<32> outputs 32, but the next layer is pinned to 64 inputs.
using Broken = grl::Network<8, grl::Layers<grl::Dense<32>, grl::Dense<16>::from<64>>>;
constexpr int broken_width = Broken::output_width;
#endif

// 2. The paper's graph Q-network with one block changed: a wider, sparse graph convolution
// and a deeper policy MLP. Everything else (encoder 8->32->32, FC after the GCN) is inherited.
struct MyArchitecture : grl::ReferenceArchitecture {
  using graph_conv = grl::GraphConv<64, grl::ReLU, grl::NoBias, grl::SparseAggregation>;
  using graph_fc = grl::Layers<grl::Dense<32>>;
  using policy = grl::Layers<grl::Dense<64>, grl::Dense<32>, grl::Dense<32>>;
};
constexpr int N = 6, F = 8, A = 3;
using MyQNet = grl::GraphQNetwork<N, F, A, float, grl::DuelingHead<A>, MyArchitecture>;
using Reference = grl::GraphQNetwork<N, F, A, float, grl::DuelingHead<A>>;

// Parameter counts by hand (W is In x Out, bias Out): what the composition must derive.
constexpr std::size_t dense(int in, int out) { return std::size_t(in) * out + out; }
constexpr std::size_t my_count = dense(8, 32) + dense(32, 32)     // encoder
                                 + 32 * 64                        // GCN 32 -> 64, no bias
                                 + dense(64, 32)                  // graph FC
                                 + dense(32 + 32, 64) + dense(64, 32) + dense(32, 32)  // policy
                                 + dense(32, 1 + A);              // dueling head: V and A
static_assert(MyQNet::parameter_count == my_count, "the composition derived other widths");

}  // namespace

int main() {
  int failures = 0;
  MyNet net(/*max_rows=*/N, /*seed=*/1);
  std::printf("Network<8, MyLayers>: %s\n  %zu parameters\n", net.describe().c_str(),
              net.parameters().size());
  failures += net.parameters().size() != dense(8, 32) + dense(32, 16) + dense(16, 4);

  // A graph with 6 slots: two present vehicles linked to each other, both agents.
  grl::GraphObservation<N, F> obs;
  obs.features.row(0) << 0.5f, 0.1f, 1, 0, 0, 0, 1, 0;
  obs.features.row(1) << 0.8f, 0.2f, 0, 1, 0, 0, 0, 1;
  obs.adjacency.topLeftCorner<2, 2>().setOnes();  // self-loops and the 0-1 edge
  obs.mask << 1, 1, 0, 0, 0, 0;

  // A GraphQNetwork reads a GraphBatch; make_batch keeps only the form of Â it uses (CSR here).
  MyQNet q_net(/*max_batch=*/1, /*seed=*/7);
  auto batch = MyQNet::make_batch(1);
  batch.set_graph(0, obs);
  const MyQNet::q_matrix& q = q_net.forward(batch);
  std::printf("\nGraphQNetwork with MyArchitecture:\n  %s\n  %zu parameters (by hand: %zu)\n",
              q_net.shape_signature().c_str(), MyQNet::parameter_count, my_count);
  std::printf("  Q of slot 0: %+.4f %+.4f %+.4f; slot 2 (masked): %g %g %g\n", q(0, 0), q(0, 1),
              q(0, 2), q(2, 0), q(2, 1), q(2, 2));
  failures += q.row(2).cwiseAbs().maxCoeff() != 0.0f;  // non-agent rows are zeroed

  Reference reference(1, 7);
  std::printf("\nReferenceArchitecture for comparison: %zu parameters\n  %s\n",
              Reference::parameter_count, reference.shape_signature().c_str());
  if (failures != 0) {
    std::printf("FAILED: %d check(s)\n", failures);
    return 1;
  }
  std::printf("\nOK\n");
  return 0;
}
