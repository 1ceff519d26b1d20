// Composition: widths derived at compile time, parameter layout, finite-difference gradients
// of a composed network (inputs and parameters, with a graph layer inside), the forward-only
// twin, and parameter copy / soft update.

#include "finite_difference.hpp"
#include "graph_fixtures.hpp"

#include <grl/graph/batch.hpp>
#include <grl/nn/network.hpp>
#include <grl/nn/parameters.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <type_traits>
#include <vector>

using namespace grl;

using Mixed = Layers<Dense<16>, GraphConv<12, ReLU, WithBias, SparseAggregation>, Dense<6, Identity, NoBias>,
                     GraphConv<5, Identity>, Dense<3, Identity>>;

TEST_CASE("Chain derives input widths and lays parameters out in layer order") {
  using C = Chain<8, double, Trainable, Mixed>;
  static_assert(C::input_width == 8 && C::output_width == 3);
  using L1 = std::tuple_element_t<1, C::layers_tuple>;
  static_assert(L1::input_width == 16 && L1::output_width == 12);
  static_assert(std::tuple_element_t<3, C::layers_tuple>::input_width == 6);
  // 8*16+16, 16*12+12, 12*6, 6*5 (no bias: GraphConv default), 5*3+3.
  CHECK(C::offset(1) == 144);
  CHECK(C::offset(2) == 144 + 204);
  CHECK(C::offset(3) == 144 + 204 + 72);
  CHECK(C::offset(4) == 144 + 204 + 72 + 30);
  CHECK(C::parameter_count == 144 + 204 + 72 + 30 + 18);
  C chain(4);
  CHECK(chain.describe() ==
        "Dense 8x16 bias relu|GraphConv 16x12 bias relu csr|Dense 12x6 nobias identity|"
        "GraphConv 6x5 nobias identity dense|Dense 5x3 bias identity");
  // A pinned input width that agrees is accepted.
  static_assert(Chain<8, float, ForwardOnly, Layers<Dense<4>::from<8>, Dense<2>::from<4>>>::output_width == 2);
}

TEST_CASE("a composed network's gradients match finite differences (inputs and parameters)") {
  constexpr int N = 6, F = 8;
  Rng rng(3);
  GraphBatch<N, F, double> batch(2, AdjacencyForms::both);
  for (int b = 0; b < 2; ++b) batch.set_graph(b, grl_test::random_observation<N, F, double>(rng, 0.5));
  Network<F, Mixed, double> net(batch.rows(), 17);
  std::vector<double> x(batch.features_data(), batch.features_data() + batch.rows() * F);
  const auto r = grl_test::random_vector(static_cast<std::size_t>(batch.rows()) * 3, 4);
  auto loss = [&] { return grl_test::dot(net.forward(x.data(), batch.rows(), batch.adjacency()), r.data(), r.size()); };
  loss();
  const double* dx = net.backward(r.data());
  const std::vector<double> dx_analytic(dx, dx + x.size());
  const std::vector<double> g(net.gradients().begin(), net.gradients().end());
  const auto gp = grl_test::numeric_gradient(net.parameters(), loss);
  const auto gx = grl_test::numeric_gradient(x, loss);
  grl_test::check_gradient(g, gp);
  grl_test::check_gradient(dx_analytic, gx);
}

template <class T>
concept HasGradients = requires(T& t) { t.gradients(); };

TEST_CASE("the forward-only twin copies parameters and computes the same outputs") {
  constexpr int N = 5, F = 8;
  Rng rng(8);
  GraphBatch<N, F, float> batch(1, AdjacencyForms::both);
  batch.set_graph(0, grl_test::random_observation<N, F, float>(rng, 0.5, 0.0));
  Network<F, Mixed> net(N, 9);
  InferenceNetwork<F, Mixed> twin(net);
  static_assert(!decltype(twin)::capability::trainable);
  static_assert(!HasGradients<decltype(twin)>, "forward-only networks have no gradients");
  static_assert(HasGradients<decltype(net)>);
  REQUIRE(twin.parameters().size() == net.parameters().size());
  CHECK(std::equal(twin.parameters().begin(), twin.parameters().end(), net.parameters().begin()));
  const float* a = net.forward(batch.features_data(), N, batch.adjacency());
  const std::vector<float> ya(a, a + N * 3);
  const float* b = twin.forward(batch.features_data(), N, batch.adjacency());
  for (int k = 0; k < N * 3; ++k) CHECK(b[k] == ya[k]);
  CHECK(std::any_of(ya.begin(), ya.end(), [](float v) { return v != 0; }));
}

TEST_CASE("same seed gives the same parameters and another seed others") {
  Network<8, Mixed> a(1, 5), b(1, 5), c(1, 6);
  CHECK(std::equal(a.parameters().begin(), a.parameters().end(), b.parameters().begin()));
  CHECK(!std::equal(a.parameters().begin(), a.parameters().end(), c.parameters().begin()));
}

TEST_CASE("copy_parameters and soft_update over flat views") {
  std::vector<double> dst = {1, 2, 3}, src = {3, 4, 5};
  soft_update<double>(dst, src, 0.25);
  CHECK(dst[0] == 1.5);
  CHECK(dst[1] == 2.5);
  CHECK(dst[2] == 3.5);
  copy_parameters<double>(dst, src);
  CHECK(dst == src);
  std::vector<double> shorter = {1, 2};
  CHECK_THROWS_WITH_AS(copy_parameters<double>(shorter, src), doctest::Contains("destination has 2"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(soft_update<double>(dst, src, 1.5), doctest::Contains("tau = 1.5"),
                       std::invalid_argument);
}
