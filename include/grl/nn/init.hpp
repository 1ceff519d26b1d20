#pragma once
// PyTorch's nn.Linear default initialisation: weights and bias uniform in
// [-1/sqrt(fan_in), 1/sqrt(fan_in)) (kaiming_uniform with a = sqrt(5) reduces to this bound).

#include <grl/nn/random.hpp>

#include <cmath>
#include <cstddef>

namespace grl {

template <class Scalar>
void init_uniform_fan_in(Scalar* values, std::size_t count, int fan_in, Rng& rng) {
  const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
  for (std::size_t i = 0; i < count; ++i)
    values[i] = static_cast<Scalar>(rng.uniform(-bound, bound));
}

}  // namespace grl
