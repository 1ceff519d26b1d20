#pragma once
// Architectures beyond the library's, for the tests of the parameter walk and the export: a
// biased CSR graph conv with several graph FC and policy layers, graph attention under
// Concat without bias, GraphSAGE with a sum, no root weight and L2 normalisation.

#include <grl/rl/q_network.hpp>

namespace grl_test {

struct OtherArchitecture : grl::ReferenceArchitecture {
  using encoder = grl::Layers<grl::Dense<16>>;
  using graph_conv = grl::GraphConv<8, grl::ReLU, grl::WithBias, grl::SparseAggregation>;
  using graph_fc = grl::Layers<grl::Dense<8>, grl::Dense<12, grl::Identity>>;
  using policy = grl::Layers<grl::Dense<10>, grl::Dense<10>, grl::Dense<6>>;
};
struct Concat4Architecture : grl::ReferenceArchitecture {
  using graph_conv = grl::GraphAttention<8, 4, grl::Identity, grl::Concat, grl::NoBias, grl::SparseAggregation>;
};
struct SumNoRootArchitecture : grl::ReferenceArchitecture {
  using graph_conv =
      grl::GraphSage<16, grl::Sum, grl::ReLU, grl::NoBias, grl::DenseAggregation, grl::NoRootWeight, grl::L2Normalize>;
};

}  // namespace grl_test
