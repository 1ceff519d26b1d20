// AgentParameters' field table and validate(): the ranges every reader of the parameters
// shares, the cross-field rules, and the agent refusing exactly what validate refuses.

#include <grl/rl/agents.hpp>
#include <grl/rl/parameters.hpp>
#include <grl/replay/prioritized.hpp>

#include <doctest/doctest.h>

#include <array>
#include <limits>
#include <set>
#include <string>
#include <string_view>

namespace {

/// The key validate() names for p, or "" when it accepts p.
std::string rejected_key(const grl::AgentParameters& p) {
  try {
    grl::validate(p);
  } catch (const grl::ParameterError& e) {
    return e.key();
  }
  return "";
}

struct KeyCollector {
  std::set<std::string, std::less<>> keys;
  void real(std::string_view k, double, const grl::fields::Range&) { keys.emplace(k); }
  template <class Int>
  void integer(std::string_view k, Int, const grl::fields::IntRange&) {
    keys.emplace(k);
  }
  template <class Enum, std::size_t K>
  void choice(std::string_view k, Enum, const std::array<std::string_view, K>&) {
    keys.emplace(k);
  }
};

}  // namespace

TEST_CASE("the defaults and the reference code's values are valid") {
  CHECK(rejected_key(grl::AgentParameters{}).empty());
  CHECK(rejected_key(grl::reference_code_parameters(true)).empty());
  CHECK(rejected_key(grl::reference_code_parameters(false)).empty());
}

TEST_CASE("the table lists every tunable field once") {
  KeyCollector c;
  const grl::AgentParameters p;
  for_each_field(p, c);
  CHECK(c.keys.size() == 23);
  for (const char* k : {"learning_rate", "gamma", "batch_size", "replay_capacity", "replay_start_size",
                        "target_update_tau", "epsilon", "epsilon_end", "loss", "exploration", "n_step",
                        "priority_alpha", "priority_beta", "priority_beta_steps", "priority_epsilon"})
    CHECK_MESSAGE(c.keys.count(k) == 1, k);
}

TEST_CASE("each field outside its range is named with its value and range") {
  grl::AgentParameters p;
  p.replay_capacity = 1;
  p.batch_size = 1;
  p.replay_start_size = 1;
  CHECK_THROWS_WITH_AS(grl::validate(p),
                       "AgentParameters: replay_capacity = 1; expected an integer in [2, 9223372036854775807]",
                       grl::ParameterError);
  p = {};
  p.batch_size = (1 << 20) + 1;
  p.replay_capacity = 1 << 22;
  CHECK(rejected_key(p) == "batch_size");
  p = {};
  p.gamma = 1.5;
  CHECK_THROWS_WITH_AS(grl::validate(p), "AgentParameters: gamma = 1.5; expected a number in [0, 1]",
                       grl::ParameterError);
  p = {};
  p.target_update_tau = 0;
  CHECK(rejected_key(p) == "target_update_tau");
  p = {};
  p.epsilon_end = -0.1;
  CHECK(rejected_key(p) == "epsilon_end");
  p = {};
  p.learning_rate = std::numeric_limits<double>::quiet_NaN();
  CHECK(rejected_key(p) == "learning_rate");
  p = {};
  p.n_step = 0;
  CHECK_THROWS_WITH_AS(grl::validate(p), "AgentParameters: n_step = 0; expected an integer in [1, 100]",
                       grl::ParameterError);
  p.n_step = 101;
  CHECK(rejected_key(p) == "n_step");
  p = {};
  p.priority_alpha = 1.5;
  CHECK_THROWS_WITH_AS(grl::validate(p), "AgentParameters: priority_alpha = 1.5; expected a number in [0, 1]",
                       grl::ParameterError);
  p = {};
  p.priority_beta = -0.1;
  CHECK(rejected_key(p) == "priority_beta");
  p = {};
  p.priority_beta_steps = -1;
  CHECK(rejected_key(p) == "priority_beta_steps");
  p = {};
  p.priority_epsilon = 0;
  CHECK_THROWS_WITH_AS(grl::validate(p), "AgentParameters: priority_epsilon = 0; expected a number in (0, 1]",
                       grl::ParameterError);
  p = {};
  p.loss = static_cast<grl::LossKind>(7);
  CHECK_THROWS_WITH_AS(grl::validate(p), doctest::Contains("expected one of squared, huber"), grl::ParameterError);
}

TEST_CASE("fields that cannot go together are named") {
  grl::AgentParameters p;
  p.replay_capacity = 16;
  p.batch_size = 32;
  p.replay_start_size = 8;
  CHECK_THROWS_WITH_AS(grl::validate(p), doctest::Contains("batch_size = 32; expected at most replay_capacity (16)"),
                       grl::ParameterError);
  // Updates that never start are the caller's choice (a benchmark drives update() itself).
  p.batch_size = 8;
  p.replay_start_size = 17;
  CHECK(rejected_key(p).empty());
}

TEST_CASE("the agent refuses what validate refuses, with the same error") {
  using Agent = grl::D3QNAgent<6, 4, 3>;
  grl::AgentParameters p;
  p.replay_capacity = 1;
  p.batch_size = 1;
  p.replay_start_size = 1;
  CHECK_THROWS_WITH_AS(Agent{p}, doctest::Contains("replay_capacity = 1"), grl::ParameterError);
  p.replay_capacity = 2;
  CHECK_NOTHROW(Agent{p});
}

TEST_CASE("Adam's and prioritized replay's fields: their options' defaults, one range for both") {
  const grl::AgentParameters p;
  const grl::AdamOptions adam;
  const grl::PriorityOptions priority;
  CHECK(p.learning_rate == adam.lr);
  CHECK(p.adam_beta1 == adam.beta1);
  CHECK(p.adam_beta2 == adam.beta2);
  CHECK(p.adam_epsilon == adam.eps);
  CHECK(p.priority_alpha == priority.alpha);
  CHECK(p.priority_beta == priority.beta);
  CHECK(p.priority_beta_steps == priority.beta_steps);
  CHECK(p.priority_epsilon == priority.epsilon);
  // The same value is refused by the agent's table and by the options' own, with the same range.
  auto expected = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const grl::ParameterError& e) {
      return e.expected();
    }
    return "accepted";
  };
  grl::AgentParameters q;
  q.adam_epsilon = 0.0;
  CHECK(expected([&] { grl::validate(q); }) == "a number > 0");
  CHECK(expected([] { grl::Adam<float>(2, {1e-3, 0.9, 0.999, 0.0}); }) == "a number > 0");
  q = {};
  q.priority_epsilon = 2.0;
  CHECK(expected([&] { grl::validate(q); }) == "a number in (0, 1]");
  CHECK(expected([] { grl::PrioritizedSampler<2, 2>(4, {0.6, 0.4, 10, 2.0}); }) == "a number in (0, 1]");
  CHECK(grl::adam_options(p).lr == p.learning_rate);
  CHECK(grl::priority_options(p).beta_steps == p.priority_beta_steps);
}
