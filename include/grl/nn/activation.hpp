#pragma once
// Activation policies. Each states its derivative in terms of its output y = f(z), which is
// all a layer keeps after forward.

namespace grl {

struct ReLU {
  static constexpr const char* name = "relu";
  static constexpr bool is_identity = false;
  template <class S>
  static S apply(S z) {
    return z > S(0) ? z : S(0);
  }
  /// f'(z) = 1 for z > 0 (then y > 0), else 0 (PyTorch's choice at z = 0).
  template <class S>
  static S derivative_from_output(S y) {
    return y > S(0) ? S(1) : S(0);
  }
};

struct Identity {
  static constexpr const char* name = "identity";
  static constexpr bool is_identity = true;
  template <class S>
  static S apply(S z) {
    return z;
  }
  template <class S>
  static S derivative_from_output(S) {
    return S(1);
  }
};

}  // namespace grl
