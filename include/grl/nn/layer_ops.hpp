#pragma once
// Steps shared by Dense and GraphConv: the activation pass, its backward, bias gradients and
// the transposed weight copy that makes dX = dZ·Wᵀ a row-major product.

#include <grl/nn/concepts.hpp>

#include <cstddef>

namespace grl::layer_ops {

/// y = act(y) in place over rows x W values.
template <Activation Act, class S>
inline void activate(S* y, std::ptrdiff_t count) {
  if constexpr (!Act::is_identity)
    for (std::ptrdiff_t i = 0; i < count; ++i) y[i] = Act::apply(y[i]);
}

/// dz = dy * act'(z) computed from the stored outputs y; returns dy itself for Identity.
template <Activation Act, class S>
inline const S* activation_backward(const S* y, const S* dy, S* dz, std::ptrdiff_t count) {
  if constexpr (Act::is_identity) {
    (void)y;
    (void)dz;
    (void)count;
    return dy;
  } else {
    for (std::ptrdiff_t i = 0; i < count; ++i) dz[i] = dy[i] * Act::derivative_from_output(y[i]);
    return dz;
  }
}

/// db[j] = sum_i dz[i, j] over rows x W.
template <int W, class S>
inline void bias_gradient(const S* dz, int rows, S* db) {
  for (int j = 0; j < W; ++j) db[j] = S(0);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < W; ++j) db[j] += dz[i * W + j];
}

/// wt (Out x In, row-major) = transpose of w (In x Out, row-major).
template <int In, int Out, class S>
inline void transpose(const S* w, S* wt) {
  for (int k = 0; k < In; ++k)
    for (int j = 0; j < Out; ++j) wt[j * In + k] = w[k * Out + j];
}

}  // namespace grl::layer_ops
