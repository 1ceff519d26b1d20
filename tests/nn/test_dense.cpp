// Dense layer: a hand-computed forward, finite-difference gradients for every activation and
// bias policy, and the parameter layout.

#include "layer_gradient_check.hpp"

#include <grl/nn/dense.hpp>

#include <doctest/doctest.h>

#include <vector>

using grl::Dense;
using grl::DenseLayer;
using grl::Identity;
using grl::NoBias;
using grl::ReLU;
using grl::Trainable;
using grl::WithBias;

TEST_CASE("Dense forward on a hand-computed 2x3 -> 2 example") {
  // W (3x2 row-major) = [[1, -1], [2, 0], [0, 3]], b = [0.5, -4].
  std::vector<double> p = {1, -1, 2, 0, 0, 3, 0.5, -4};
  const std::vector<double> x = {1, 2, 3,  //
                                 -1, 0, 1};
  DenseLayer<3, 2, Identity, WithBias, double, Trainable> lin(2);
  const double* y = lin.forward(p.data(), x.data(), 2);
  // Row 0: [1+4+0+0.5, -1+0+9-4] = [5.5, 4]; row 1: [-1+0+0+0.5, 1+0+3-4] = [-0.5, 0].
  CHECK(y[0] == 5.5);
  CHECK(y[1] == 4);
  CHECK(y[2] == -0.5);
  CHECK(y[3] == 0);
  DenseLayer<3, 2, ReLU, WithBias, double, Trainable> relu(2);
  const double* yr = relu.forward(p.data(), x.data(), 2);
  CHECK(yr[0] == 5.5);
  CHECK(yr[2] == 0);
  DenseLayer<3, 2, Identity, NoBias, double, Trainable> nobias(2);
  CHECK(decltype(nobias)::parameter_count == 6);
  CHECK(nobias.forward(p.data(), x.data(), 2)[0] == 5);
}

TEST_CASE("Dense backward on the hand-computed example") {
  std::vector<double> p = {1, -1, 2, 0, 0, 3, 0.5, -4};
  const std::vector<double> x = {1, 2, 3, -1, 0, 1};
  DenseLayer<3, 2, Identity, WithBias, double, Trainable> lin(2);
  lin.forward(p.data(), x.data(), 2);
  const std::vector<double> dy = {1, 0, 0, 2};  // dL/dy
  std::vector<double> g(8);
  const double* dx = lin.backward(p.data(), g.data(), dy.data());
  // dW = xᵀ dy = [[1, -2], [2, 0], [3, 2]], db = [1, 2], dx = dy Wᵀ = [[1, 2, 0], [-2, 0, 6]].
  const std::vector<double> dW = {1, -2, 2, 0, 3, 2, 1, 2};
  for (int k = 0; k < 8; ++k) CHECK(g[k] == dW[k]);
  const std::vector<double> dx_expected = {1, 2, 0, -2, 0, 6};
  for (int k = 0; k < 6; ++k) CHECK(dx[k] == dx_expected[k]);
}

TEST_CASE_TEMPLATE("Dense gradients match finite differences", L,
                   DenseLayer<8, 32, ReLU, WithBias, double, Trainable>,
                   DenseLayer<32, 32, ReLU, WithBias, double, Trainable>,
                   DenseLayer<64, 32, ReLU, NoBias, double, Trainable>,
                   DenseLayer<32, 3, Identity, WithBias, double, Trainable>,
                   DenseLayer<5, 7, Identity, NoBias, double, Trainable>) {
  grl_test::check_layer_gradients<L>(11, {}, 21);
}

TEST_CASE("activations: values and derivatives from the output") {
  CHECK(ReLU::apply(-2.0) == 0.0);
  CHECK(ReLU::apply(3.0f) == 3.0f);
  CHECK(ReLU::derivative_from_output(0.0) == 0.0);
  CHECK(ReLU::derivative_from_output(0.5) == 1.0);
  CHECK(Identity::apply(-2.0) == -2.0);
  CHECK(Identity::derivative_from_output(-5.0) == 1.0);
  // The finite-difference derivative of ReLU away from 0 equals derivative_from_output(y).
  for (double z : {-1.3, -0.2, 0.4, 2.5}) {
    const double h = 1e-6;
    const double fd = (ReLU::apply(z + h) - ReLU::apply(z - h)) / (2 * h);
    CHECK(fd == doctest::Approx(ReLU::derivative_from_output(ReLU::apply(z))).epsilon(1e-9));
  }
}

TEST_CASE("Dense rejects more rows than its workspaces hold") {
  DenseLayer<3, 2, Identity, WithBias, double, Trainable> lin(2);
  std::vector<double> p(8), x(9);
  CHECK_THROWS_WITH_AS(lin.forward(p.data(), x.data(), 3), doctest::Contains("rows = 3"),
                       std::out_of_range);
  using Lin = DenseLayer<3, 2, Identity, WithBias, double, Trainable>;
  CHECK_THROWS_AS(Lin(0), std::invalid_argument);
}
