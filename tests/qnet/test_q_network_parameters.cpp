// The Q-network's parameter walk: its names and shapes, every parameter visited once, the
// mutable walk writing into the network, and what is made from it: the shape signature (the
// exact strings checkpoints store) and the shape difference that checkpoint errors report.

#include "test_architectures.hpp"

#include <grl/io/checkpoint.hpp>
#include <grl/rl/q_network.hpp>

#include <doctest/doctest.h>

#include <cstddef>
#include <string>
#include <vector>

using namespace grl;

namespace {

using Other = grl_test::OtherArchitecture;
using Concat4 = grl_test::Concat4Architecture;
using SumNoRoot = grl_test::SumNoRootArchitecture;

template <class Arch>
using PlainNet = GraphQNetwork<40, 8, 3, float, PlainHead<3>, Arch>;
template <class Arch>
using DuelingNet = GraphQNetwork<40, 8, 3, float, DuelingHead<3>, Arch>;

struct Visit {
  std::string name;
  std::vector<std::size_t> shape;
  std::size_t offset;
};

template <class Net>
std::vector<Visit> walk(const Net& net) {
  std::vector<Visit> v;
  net.for_each_parameter([&](const NamedParameter<const float>& p) { v.push_back({p.name, p.shape(), p.offset}); });
  return v;
}

}  // namespace

TEST_CASE("the shape signatures of the four networks with both heads are the ones checkpoints hold") {
  const std::string body = "GraphQNetwork<N=40,F=8,A=3>[Dense 8x32 bias relu|Dense 32x32 bias relu|";
  const std::string tail = "|Dense 32x32 bias relu|Concat 64|Dense 64x32 bias relu|Dense 32x32 bias relu|";
  const std::string plain = "Dense 32x3 bias identity]", dueling = "DuelingHead 32x(1+3)]";
  const std::string gcn = "GraphConv 32x32 nobias relu dense", blind = "GraphConv 32x32 nobias relu self_loops",
                    gat = "GraphAttention 32x32 heads 4 mean bias relu dense",
                    sage = "GraphSage 32x32 mean root nonorm bias relu dense";
  CHECK(PlainNet<ReferenceArchitecture>(1, 0).shape_signature() == body + gcn + tail + plain);
  CHECK(DuelingNet<ReferenceArchitecture>(1, 0).shape_signature() == body + gcn + tail + dueling);
  CHECK(PlainNet<SelfLoopArchitecture>(1, 0).shape_signature() == body + blind + tail + plain);
  CHECK(DuelingNet<SelfLoopArchitecture>(1, 0).shape_signature() == body + blind + tail + dueling);
  CHECK(PlainNet<GatArchitecture>(1, 0).shape_signature() == body + gat + tail + plain);
  CHECK(DuelingNet<GatArchitecture>(1, 0).shape_signature() == body + gat + tail + dueling);
  CHECK(PlainNet<SageArchitecture>(1, 0).shape_signature() == body + sage + tail + plain);
  CHECK(DuelingNet<SageArchitecture>(1, 0).shape_signature() == body + sage + tail + dueling);
  CHECK(GraphQNetwork<6, 4, 2, float, PlainHead<2>, Concat4>(1, 0).shape_signature() ==
        "GraphQNetwork<N=6,F=4,A=2>[Dense 4x32 bias relu|Dense 32x32 bias relu|GraphAttention 32x8 heads 4 concat "
        "nobias identity csr|Dense 8x32 bias relu|Concat 64|Dense 64x32 bias relu|Dense 32x32 bias relu|Dense 32x2 "
        "bias identity]");
  CHECK(GraphQNetwork<6, 4, 2, float, PlainHead<2>, SumNoRoot>(1, 0).shape_signature() ==
        "GraphQNetwork<N=6,F=4,A=2>[Dense 4x32 bias relu|Dense 32x32 bias relu|GraphSage 32x16 sum noroot l2norm "
        "nobias relu dense|Dense 16x32 bias relu|Concat 64|Dense 64x32 bias relu|Dense 32x32 bias relu|Dense 32x2 "
        "bias identity]");
}

TEST_CASE("the reference network's walk: PyTorch's names and shapes, in parameter order") {
  const DuelingNet<ReferenceArchitecture> net(1, 3);
  const auto v = walk(net);
  std::vector<std::string> names;
  for (const auto& b : v) names.push_back(b.name);
  CHECK(names == std::vector<std::string>{"encoder.0.weight", "encoder.0.bias", "encoder.1.weight", "encoder.1.bias",
                                          "graph_conv.weight", "graph_fc.0.weight", "graph_fc.0.bias",
                                          "policy.0.weight", "policy.0.bias", "policy.1.weight", "policy.1.bias",
                                          "head.value.weight", "head.value.bias", "head.advantage.weight",
                                          "head.advantage.bias"});
  CHECK(v[0].shape == std::vector<std::size_t>{32, 8});
  CHECK(v[1].shape == std::vector<std::size_t>{32});
  CHECK(v[1].offset == 8 * 32);
  CHECK(v[7].shape == std::vector<std::size_t>{32, 64});
  CHECK(v[11].shape == std::vector<std::size_t>{1, 32});
  CHECK(v[13].shape == std::vector<std::size_t>{3, 32});
  CHECK(v[13].offset == v[11].offset + 1);  // the advantage columns follow the value column in each row
  CHECK(v[14].offset == net.parameter_count - 3);

  const auto gat = walk(PlainNet<GatArchitecture>(1, 3));
  CHECK(gat[4].name == "graph_conv.lin.weight");
  CHECK(gat[4].shape == std::vector<std::size_t>{128, 32});
  CHECK(gat[5].name == "graph_conv.att_src");
  CHECK(gat[5].shape == std::vector<std::size_t>{1, 4, 32});
  CHECK(gat[6].name == "graph_conv.att_dst");
  CHECK(gat[7].name == "graph_conv.bias");
  const auto sage = walk(PlainNet<SageArchitecture>(1, 3));
  CHECK(sage[4].name == "graph_conv.lin_l.weight");
  CHECK(sage[5].name == "graph_conv.lin_r.weight");
  CHECK(sage[5].offset == sage[4].offset + 32 * 32);
  CHECK(sage[6].name == "graph_conv.lin_l.bias");
  const auto bare = walk(GraphQNetwork<6, 4, 2, float, PlainHead<2>, SumNoRoot>(1, 3));
  CHECK(bare[4].name == "graph_conv.lin_l.weight");
  CHECK(bare[5].name == "graph_fc.0.weight");  // no root weight, no bias
}

TEST_CASE_TEMPLATE("the walk visits every parameter exactly once", Net, PlainNet<ReferenceArchitecture>,
                   DuelingNet<SelfLoopArchitecture>, DuelingNet<GatArchitecture>, PlainNet<SageArchitecture>,
                   DuelingNet<Other>, PlainNet<Concat4>, DuelingNet<SumNoRoot>) {
  const Net net(1, 5);
  const float* base = net.parameters().data();
  std::vector<int> visits(Net::parameter_count, 0);
  net.for_each_parameter([&](const NamedParameter<const float>& p) {
    CHECK(p.data == base + p.offset);
    for (std::size_t r = 0; r < p.block.rows; ++r)
      for (std::size_t c = 0; c < p.block.cols; ++c) ++visits[static_cast<std::size_t>(&p(r, c) - base)];
    std::size_t n = 1;
    for (auto d : p.shape()) n *= d;
    CHECK(n == p.size());
  });
  for (std::size_t i = 0; i < visits.size(); ++i) {
    INFO("parameter " << i);
    CHECK(visits[i] == 1);
  }
}

TEST_CASE("the mutable walk writes the network's parameters, torch_values reads them in PyTorch's order") {
  DuelingNet<ReferenceArchitecture> net(1, 5);
  net.for_each_parameter([](const NamedParameter<float>& p) {
    if (p.name == "head.advantage.weight") p(2, 1) = 42.0f;  // grl's row 2 (input 2), column 1 (action 1)
    if (p.name == "encoder.0.bias") p(0, 31) = -7.0f;
  });
  const std::size_t head = DuelingNet<ReferenceArchitecture>::parameter_count - 32 * 4 - 4;
  CHECK(net.parameters()[head + 2 * 4 + 1 + 1] == 42.0f);
  CHECK(net.parameters()[8 * 32 + 31] == -7.0f);
  const DuelingNet<ReferenceArchitecture>& cnet = net;
  cnet.for_each_parameter([](const NamedParameter<const float>& p) {
    if (p.name == "head.advantage.weight") CHECK(p.torch_values()[1 * 32 + 2] == 42.0f);  // (action, input)
  });
}

TEST_CASE("shape elements are the signature's, each layer's named, and the checkpoint error names the layer") {
  const DuelingNet<ReferenceArchitecture> net(1, 0);
  const auto elements = net.shape_elements();
  std::vector<std::string> texts, layers;
  for (const auto& e : elements) {
    texts.push_back(e.text);
    layers.push_back(e.layer);
  }
  CHECK(texts == io::detail::signature_elements(net.shape_signature()));
  CHECK(layers == std::vector<std::string>{"", "", "", "", "encoder.0", "encoder.1", "graph_conv", "graph_fc.0", "",
                                           "policy.0", "policy.1", "head"});
  const std::string gat = DuelingNet<GatArchitecture>(1, 0).shape_signature();
  CHECK(io::describe_shape_difference(gat, net.shape_signature(), elements)
            .starts_with("shape element 6 differs: 'GraphAttention 32x32 heads 4 mean bias relu dense' in the file, "
                         "'GraphConv 32x32 nobias relu dense' in this network (layer graph_conv)"));
  CHECK(io::describe_shape_difference(net.shape_signature(), net.shape_signature(), elements).empty());
}
