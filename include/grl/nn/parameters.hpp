#pragma once
// Operations on flat parameter views: hard copy and Polyak (soft) averaging, used for target
// networks. Both check lengths so two differently shaped networks are never mixed silently.

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>

namespace grl {

namespace detail {
inline void check_same_length(const char* who, std::size_t dst, std::size_t src) {
  if (dst != src)
    throw std::invalid_argument(std::string(who) + ": destination has " + std::to_string(dst) +
                                " parameters, source " + std::to_string(src) + "; expected equal");
}
}  // namespace detail

/// dst = src.
template <class Scalar>
void copy_parameters(std::span<Scalar> dst, std::span<const Scalar> src) {
  detail::check_same_length("copy_parameters", dst.size(), src.size());
  for (std::size_t i = 0; i < dst.size(); ++i) dst[i] = src[i];
}

/// dst = (1 - tau) dst + tau src, tau in [0, 1].
template <class Scalar>
void soft_update(std::span<Scalar> dst, std::span<const Scalar> src, double tau) {
  detail::check_same_length("soft_update", dst.size(), src.size());
  if (!(tau >= 0 && tau <= 1))
    throw std::invalid_argument("soft_update: tau = " + std::to_string(tau) + ", expected 0 <= tau <= 1");
  // 1 − τ in Scalar arithmetic, so τ and 1 − τ are the pair the caller's precision gives.
  const Scalar t = static_cast<Scalar>(tau), keep = Scalar(1) - t;
  for (std::size_t i = 0; i < dst.size(); ++i) dst[i] = t * src[i] + keep * dst[i];
}

}  // namespace grl
