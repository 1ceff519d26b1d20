#pragma once
// The options of proportional prioritized replay (replay/prioritized.hpp) and their field
// table: the defaults and ranges AgentParameters' priority_* fields take too.

#include <grl/core/fields.hpp>

#include <concepts>
#include <cstdint>
#include <string_view>
#include <type_traits>

namespace grl {

/// α, β0 and its annealing, ε of proportional prioritized replay (Schaul et al.'s values for
/// the proportional variant: α 0.6, β from 0.4 to 1).
struct PriorityOptions {
  double alpha = 0.6;                 ///< priority exponent: 0 uniform, 1 fully proportional
  double beta = 0.4;                  ///< importance-sampling exponent at step 0
  std::int64_t beta_steps = 200'000;  ///< steps over which β grows linearly to 1 (0: β = 1 throughout)
  double epsilon = 1e-6;              ///< added to |δ|: no transition's priority is 0
};

/// The keys the options go by in a field table (AgentParameters names them its own way).
struct PriorityKeys {
  std::string_view alpha = "alpha", beta = "beta", beta_steps = "beta_steps", epsilon = "epsilon";
};

/// The options' fields and their ranges, listed once (grl/core/fields.hpp): PriorityOptions'
/// field table and, under its keys, AgentParameters'.
template <class Real, class Int, class Visitor>
void priority_fields(Visitor&& v, const PriorityKeys& k, Real& alpha, Real& beta, Int& beta_steps, Real& epsilon) {
  using fields::IntRange;
  using fields::Range;
  v.real(k.alpha, alpha, Range::unit());
  v.real(k.beta, beta, Range::unit());
  v.integer(k.beta_steps, beta_steps, IntRange::at_least(0));
  v.real(k.epsilon, epsilon, Range{0.0, 1.0, true, false});
}

template <class Options, class Visitor>
  requires std::same_as<std::remove_const_t<Options>, PriorityOptions>
void for_each_field(Options& o, Visitor&& v) {
  priority_fields(v, PriorityKeys{}, o.alpha, o.beta, o.beta_steps, o.epsilon);
}

}  // namespace grl
