// Adam against a two-step update worked out by hand (and torch.optim.Adam's formula), SGD,
// and the optimizers' error messages.

#include <grl/nn/optimizer.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

TEST_CASE("Adam matches a hand-computed two-step update") {
  // lr = 0.1, b1 = 0.9, b2 = 0.999, eps = 1e-4; p0 = [1, -2]; g1 = [0.5, -1], g2 = [-0.25, 2].
  grl::Adam<double> adam(2, {0.1, 0.9, 0.999, 1e-4});
  std::vector<double> p = {1, -2};
  adam.step(p, std::vector<double>{0.5, -1});
  // Step 1: m = 0.1 g, v = 0.001 g², m̂ = g, v̂ = g²: p -= 0.1 * g / (|g| + 1e-4).
  CHECK(p[0] == doctest::Approx(1 - 0.1 * 0.5 / (0.5 + 1e-4)).epsilon(1e-14));
  CHECK(p[1] == doctest::Approx(-2 + 0.1 * 1 / (1 + 1e-4)).epsilon(1e-14));
  adam.step(p, std::vector<double>{-0.25, 2});
  // Step 2, coordinate 0: m = 0.9*0.05 + 0.1*(-0.25) = 0.02, v = 0.999*0.00025 + 0.001*0.0625
  // = 0.00031225; m̂ = 0.02/0.19, v̂ = 0.00031225/0.001999.
  const double m0 = 0.02 / 0.19, v0 = 0.00031225 / (1 - 0.999 * 0.999);
  const double p0 = 1 - 0.1 * 0.5 / (0.5 + 1e-4) - 0.1 * m0 / (std::sqrt(v0) + 1e-4);
  // Coordinate 1: m = 0.9*(-0.1) + 0.1*2 = 0.11, v = 0.999*0.001 + 0.001*4 = 0.004999.
  const double m1 = 0.11 / 0.19, v1 = 0.004999 / (1 - 0.999 * 0.999);
  const double p1 = -2 + 0.1 * 1 / (1 + 1e-4) - 0.1 * m1 / (std::sqrt(v1) + 1e-4);
  CHECK(p[0] == doctest::Approx(p0).epsilon(1e-12));
  CHECK(p[1] == doctest::Approx(p1).epsilon(1e-12));
  CHECK(adam.step_count() == 2);
  // State is [m, v].
  REQUIRE(adam.state().size() == 4);
  CHECK(adam.state()[0] == doctest::Approx(0.02).epsilon(1e-14));
  CHECK(adam.state()[1] == doctest::Approx(0.11).epsilon(1e-14));
  CHECK(adam.state()[2] == doctest::Approx(0.00031225).epsilon(1e-12));
  CHECK(adam.state()[3] == doctest::Approx(0.004999).epsilon(1e-12));
}

TEST_CASE("Adam's defaults are the reference code's") {
  const grl::AdamOptions o;
  CHECK(o.lr == 1e-4);
  CHECK(o.beta1 == 0.9);
  CHECK(o.beta2 == 0.999);
  CHECK(o.eps == 1e-4);
}

TEST_CASE("Adam and SGD reject spans of the wrong size and bad options") {
  grl::Adam<float> adam(3);
  std::vector<float> p(3), g(2);
  CHECK_THROWS_WITH_AS(adam.step(p, g), doctest::Contains("grads 2"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(grl::Adam<float>(3, {0.0, 0.9, 0.999, 1e-4}), doctest::Contains("lr = 0"),
                       std::invalid_argument);
  grl::Sgd<float> sgd(3, 0.5);
  CHECK_THROWS_AS(sgd.step(p, g), std::invalid_argument);
  CHECK_THROWS_WITH_AS(grl::Sgd<float>(3, -1.0), doctest::Contains("lr = -1"), std::invalid_argument);
}

TEST_CASE("SGD steps p -= lr g") {
  grl::Sgd<double> sgd(2, 0.5);
  std::vector<double> p = {1, 2};
  sgd.step(p, std::vector<double>{2, -4});
  CHECK(p[0] == 0);
  CHECK(p[1] == 4);
  CHECK(sgd.step_count() == 1);
}

TEST_CASE("Adam restores its step counter and resets") {
  grl::Adam<double> adam(1, {0.1});
  std::vector<double> p = {0};
  adam.step(p, std::vector<double>{1});
  adam.set_step_count(7);
  CHECK(adam.step_count() == 7);
  adam.reset();
  CHECK(adam.step_count() == 0);
  CHECK(adam.state()[0] == 0);
  CHECK_THROWS_AS(adam.set_step_count(-1), std::invalid_argument);
}
