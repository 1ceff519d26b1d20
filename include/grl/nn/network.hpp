#pragma once
// A composed network that owns its parameters: Network (trainable: gradients and backward)
// and its forward-only twin InferenceNetwork (no gradient buffers), for target networks.

#include <grl/graph/adjacency.hpp>
#include <grl/nn/activation.hpp>
#include <grl/nn/chain.hpp>
#include <grl/nn/concepts.hpp>
#include <grl/nn/dense.hpp>
#include <grl/nn/graph_attention.hpp>
#include <grl/nn/graph_conv.hpp>
#include <grl/nn/graph_sage.hpp>
#include <grl/nn/parameter_store.hpp>
#include <grl/core/rng.hpp>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace grl {

/// Layers List bound to input width In, with one flat parameter vector (and, if trainable,
/// one flat gradient vector of the same layout). All workspaces are sized for max_rows.
template <int In, LayerList List, class Scalar = float, Capability Cap = Trainable>
class BasicNetwork : public ParameterStore<Scalar, Cap> {
  using store = ParameterStore<Scalar, Cap>;
  using store::grads_;
  using store::params_;

 public:
  using chain_type = Chain<In, Scalar, Cap, List>;
  using scalar_type = Scalar;
  using capability = Cap;
  using inference_type = BasicNetwork<In, List, Scalar, ForwardOnly>;
  static constexpr int input_width = In;
  static constexpr int output_width = chain_type::output_width;
  static constexpr std::size_t parameter_count = chain_type::parameter_count;

  /// Parameters initialised as PyTorch's nn.Linear default from `seed`.
  BasicNetwork(int max_rows, std::uint64_t seed)
      : store(parameter_count), max_rows_(max_rows), chain_(max_rows) {
    Rng rng(seed);
    chain_type::init_parameters(params_.data(), rng);
  }

  /// A forward-only copy of a trainable network's parameters.
  template <class OtherCap>
    requires(!Cap::trainable && OtherCap::trainable)
  explicit BasicNetwork(const BasicNetwork<In, List, Scalar, OtherCap>& source)
      : store(parameter_count), max_rows_(source.max_rows()), chain_(source.max_rows()) {
    this->copy_parameters_from(source.parameters());
  }

  /// rows x In (row-major) -> rows x output_width; adj is needed by graph layers only.
  const Scalar* forward(const Scalar* x, int rows, const AdjacencyView<Scalar>& adj = {}) {
    return chain_.forward(params_.data(), x, rows, adj);
  }
  /// SETS gradients() from dL/d(output) of the last forward; returns dL/dx.
  const Scalar* backward(const Scalar* dy)
    requires Cap::trainable
  {
    return chain_.backward(params_.data(), grads_.data(), dy, true);
  }

  int max_rows() const { return max_rows_; }
  chain_type& chain() { return chain_; }
  std::string describe() const { return chain_.describe(); }

 private:
  int max_rows_;
  chain_type chain_;
};

template <int In, LayerList List, class Scalar = float>
  requires ChainsFrom<List, In>
using Network = BasicNetwork<In, List, Scalar, Trainable>;
template <int In, LayerList List, class Scalar = float>
  requires ChainsFrom<List, In>
using InferenceNetwork = BasicNetwork<In, List, Scalar, ForwardOnly>;

}  // namespace grl
