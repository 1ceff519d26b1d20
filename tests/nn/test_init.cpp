// PyTorch-default initialisation and the seeded generator.

#include <grl/nn/dense.hpp>
#include <grl/nn/init.hpp>
#include <grl/core/rng.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

TEST_CASE("init_uniform_fan_in stays within ±1/sqrt(fan_in) and fills the range") {
  grl::Rng rng(1);
  std::vector<double> w(20000);
  grl::init_uniform_fan_in(w.data(), w.size(), 25, rng);
  double lo = 1, hi = -1, mean = 0;
  for (double v : w) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    mean += v / static_cast<double>(w.size());
  }
  CHECK(lo >= -0.2);
  CHECK(hi < 0.2);
  CHECK(lo < -0.199);  // 20000 draws: the ends are reached within 1e-3 with near certainty
  CHECK(hi > 0.199);
  CHECK(std::abs(mean) < 0.005);  // 5 sigma of the mean of U(-0.2, 0.2)
}

TEST_CASE("layer init covers weights and bias with the layer's fan-in") {
  using L = grl::DenseLayer<4, 3, grl::ReLU, grl::WithBias, float, grl::ForwardOnly>;
  grl::Rng rng(2);
  std::vector<float> p(L::parameter_count, 9.f);
  L::init_parameters(p.data(), rng);
  for (float v : p) CHECK(std::abs(v) < 0.5f);  // 1/sqrt(4)
}

TEST_CASE("Rng is deterministic per seed and uniform01 stays below 1") {
  grl::Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a(), y = b(), z = c();
    CHECK(x == y);
    differs = differs || x != z;
  }
  CHECK(differs);
  for (int i = 0; i < 1000; ++i) {
    const double u = a.uniform01();
    CHECK(u >= 0.0);
    CHECK(u < 1.0);
    CHECK(a.below(3) < 3);
  }
}

TEST_CASE("Rng from seed 0 is not degenerate") {
  grl::Rng r(0);
  int zeros = 0;
  for (int i = 0; i < 64; ++i) zeros += r() == 0;
  CHECK(zeros == 0);
}
