#pragma once
// First-order optimizers over flat parameter/gradient spans. State is allocated once in the
// constructor; step() never allocates.

#include <grl/core/fields.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace grl {

namespace detail {
inline void check_span_sizes(const char* who, std::size_t expected, std::size_t params,
                             std::size_t grads) {
  if (params != expected || grads != expected)
    throw std::invalid_argument(std::string(who) + "::step: params has " + std::to_string(params) +
                                " and grads " + std::to_string(grads) + " values, expected " +
                                std::to_string(expected) + " (the size given at construction)");
}
}  // namespace detail

/// Adam's hyper-parameters: the defaults of AgentParameters' too. eps defaults to the
/// reference code's 1e-4 (PyTorch's is 1e-8).
struct AdamOptions {
  double lr = 1e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-4;
};

/// The keys Adam's fields go by in a field table (AgentParameters names them its own way).
struct AdamKeys {
  std::string_view lr = "lr", beta1 = "beta1", beta2 = "beta2", eps = "eps";
};

/// Adam's fields and their ranges, listed once (grl/core/fields.hpp): AdamOptions' field table
/// and, under its keys, AgentParameters'.
template <class Real, class Visitor>
void adam_fields(Visitor&& v, const AdamKeys& k, Real& lr, Real& beta1, Real& beta2, Real& eps) {
  using fields::Range;
  v.real(k.lr, lr, Range::positive());
  v.real(k.beta1, beta1, Range{0.0, 1.0, false, true});
  v.real(k.beta2, beta2, Range{0.0, 1.0, false, true});
  v.real(k.eps, eps, Range::positive());
}

template <class Options, class Visitor>
  requires std::same_as<std::remove_const_t<Options>, AdamOptions>
void for_each_field(Options& o, Visitor&& v) {
  adam_fields(v, AdamKeys{}, o.lr, o.beta1, o.beta2, o.eps);
}

/// Adam (Kingma & Ba 2015) exactly as torch.optim.Adam without weight decay or amsgrad:
/// m = b1 m + (1-b1) g; v = b2 v + (1-b2) g²; p -= lr (m / (1-b1^t)) / (sqrt(v / (1-b2^t)) + eps).
template <class Scalar>
class Adam {
 public:
  /// Throws ParameterError (a std::invalid_argument) naming an option outside its range.
  Adam(std::size_t n_params, AdamOptions options = {})
      : n_(n_params), options_(options), state_(2 * n_params, Scalar(0)) {
    for_each_field(options_, fields::RangeCheck("Adam"));
  }

  void step(std::span<Scalar> params, std::span<const Scalar> grads) {
    detail::check_span_sizes("Adam", n_, params.size(), grads.size());
    ++t_;
    const double b1 = options_.beta1, b2 = options_.beta2;
    const double c1 = 1.0 - std::pow(b1, static_cast<double>(t_));
    const double c2 = 1.0 - std::pow(b2, static_cast<double>(t_));
    // Same operation order as PyTorch's single-tensor Adam: denom = sqrt(v)/sqrt(c2) + eps,
    // p -= (lr / c1) * m / denom.
    const Scalar step_size = static_cast<Scalar>(options_.lr / c1);
    const Scalar sqrt_c2 = static_cast<Scalar>(std::sqrt(c2));
    const Scalar eps = static_cast<Scalar>(options_.eps);
    const Scalar sb1 = static_cast<Scalar>(b1), sb2 = static_cast<Scalar>(b2);
    Scalar* m = state_.data();
    Scalar* v = state_.data() + n_;
    for (std::size_t i = 0; i < n_; ++i) {
      const Scalar g = grads[i];
      m[i] = sb1 * m[i] + (Scalar(1) - sb1) * g;
      v[i] = sb2 * v[i] + (Scalar(1) - sb2) * g * g;
      params[i] -= step_size * m[i] / (std::sqrt(v[i]) / sqrt_c2 + eps);
    }
  }

  /// First and second moments, [m (n values), v (n values)], for checkpoints.
  std::span<Scalar> state() { return state_; }
  std::span<const Scalar> state() const { return state_; }
  long long step_count() const { return t_; }
  /// Restores the step counter with the moments (checkpoint load).
  void set_step_count(long long t) {
    if (t < 0) throw std::invalid_argument("Adam::set_step_count: t = " + std::to_string(t) + ", expected >= 0");
    t_ = t;
  }
  void reset() {
    std::fill(state_.begin(), state_.end(), Scalar(0));
    t_ = 0;
  }
  std::size_t size() const { return n_; }
  const AdamOptions& options() const { return options_; }

 private:
  std::size_t n_;
  AdamOptions options_;
  std::vector<Scalar> state_;
  long long t_ = 0;
};

/// Plain stochastic gradient descent: p -= lr * g.
template <class Scalar>
class Sgd {
 public:
  Sgd(std::size_t n_params, double lr) : n_(n_params), lr_(lr) {
    if (!(lr > 0)) throw std::invalid_argument("Sgd: lr = " + std::to_string(lr) + ", expected > 0");
  }
  void step(std::span<Scalar> params, std::span<const Scalar> grads) {
    detail::check_span_sizes("Sgd", n_, params.size(), grads.size());
    const Scalar lr = static_cast<Scalar>(lr_);
    for (std::size_t i = 0; i < n_; ++i) params[i] -= lr * grads[i];
    ++t_;
  }
  long long step_count() const { return t_; }
  std::size_t size() const { return n_; }

 private:
  std::size_t n_;
  double lr_;
  long long t_ = 0;
};

}  // namespace grl
