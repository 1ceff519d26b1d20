#pragma once
// The flat parameter (and, if trainable, gradient) vectors a network owns, with the views that
// optimizers, copies and soft target updates use.

#include <grl/nn/concepts.hpp>
#include <grl/nn/parameters.hpp>

#include <cstddef>
#include <span>
#include <vector>

namespace grl {

/// Base of networks: parameters() and, for Trainable, gradients() of the same length and order.
template <class Scalar, Capability Cap>
class ParameterStore {
 public:
  std::span<Scalar> parameters() { return params_; }
  std::span<const Scalar> parameters() const { return params_; }
  std::span<Scalar> gradients()
    requires Cap::trainable
  {
    return grads_;
  }
  std::span<const Scalar> gradients() const
    requires Cap::trainable
  {
    return grads_;
  }
  /// Copies parameters of an identically shaped network (same length and order; throws
  /// otherwise).
  void copy_parameters_from(std::span<const Scalar> source) { copy_parameters(parameters(), source); }

 protected:
  explicit ParameterStore(std::size_t count)
      : params_(count, Scalar(0)), grads_(Cap::trainable ? count : 0, Scalar(0)) {}

  std::vector<Scalar> params_;
  std::vector<Scalar> grads_;
};

}  // namespace grl
