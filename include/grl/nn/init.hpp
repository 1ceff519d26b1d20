#pragma once
// Parameter initialisations. PyTorch's nn.Linear default: weights and bias uniform in
// [-1/sqrt(fan_in), 1/sqrt(fan_in)) (kaiming_uniform with a = sqrt(5) reduces to this bound).
// Glorot (Xavier) uniform, which PyG's GATConv uses for its weights and attention vectors.

#include <grl/core/rng.hpp>

#include <cmath>
#include <cstddef>

namespace grl {

template <class Scalar>
void init_uniform_fan_in(Scalar* values, std::size_t count, int fan_in, Rng& rng) {
  const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
  for (std::size_t i = 0; i < count; ++i)
    values[i] = static_cast<Scalar>(rng.uniform(-bound, bound));
}

/// Uniform in [-b, b) with b = sqrt(6 / (fan_in + fan_out)) (Glorot & Bengio 2010; PyG's
/// `glorot`, which takes fan_in + fan_out from the tensor's last two dimensions).
template <class Scalar>
void init_glorot_uniform(Scalar* values, std::size_t count, int fan_in, int fan_out, Rng& rng) {
  const double bound = std::sqrt(6.0 / static_cast<double>(fan_in + fan_out));
  for (std::size_t i = 0; i < count; ++i)
    values[i] = static_cast<Scalar>(rng.uniform(-bound, bound));
}

}  // namespace grl
