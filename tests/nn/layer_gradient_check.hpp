#pragma once
// Finite-difference check of one bound layer (double): parameters and inputs.

#include "finite_difference.hpp"

#include <grl/graph/adjacency.hpp>
#include <grl/core/rng.hpp>

#include <span>
#include <vector>

namespace grl_test {

template <class Layer>
void check_layer_gradients(int rows, const grl::AdjacencyView<double>& adj, std::uint64_t seed) {
  constexpr int In = Layer::input_width, Out = Layer::output_width;
  Layer layer(rows);
  std::vector<double> p(Layer::parameter_count);
  grl::Rng rng(seed);
  Layer::init_parameters(p.data(), rng);
  // Biases are 0 in some layers' defaults elsewhere; make them random to exercise them.
  auto x = random_vector(static_cast<std::size_t>(rows) * In, seed + 1);
  const auto r = random_vector(static_cast<std::size_t>(rows) * Out, seed + 2);
  auto loss = [&] { return dot(layer.forward(p.data(), x.data(), rows, adj), r.data(), r.size()); };

  loss();
  std::vector<double> g(Layer::parameter_count, -7.0);  // garbage: backward must SET it
  const double* dx = layer.backward(p.data(), g.data(), r.data(), true);
  const std::vector<double> dx_analytic(dx, dx + x.size());

  const auto gp = numeric_gradient(p, loss);
  const auto gx = numeric_gradient(x, loss);
  check_gradient(g, gp);
  check_gradient(dx_analytic, gx);
}

}  // namespace grl_test
