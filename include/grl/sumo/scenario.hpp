#pragma once
// What a SUMO scenario supplies, as concepts: ScenarioEnvironment (scenario_environment.hpp)
// turns any type that satisfies Scenario into a grl::GraphEnvironment on libsumo or TraCI.
// The ramp (sumo/ramp/) and the merge (sumo/merge/) are the two grl ships; docs/extending.md
// and examples/10_custom_scenario.cpp show a third written from scratch.
//
// A scenario S has
//  - compile-time sizes: S::num_nodes (N vehicle slots), S::num_features (F), S::num_actions (A);
//  - names written once: S::name, S::feature_names (F of them: the node-feature layout the
//    export, the probe and the docs read), S::action_names (A of them), S::no_op_action (the
//    action that asks for nothing: the passive baseline's);
//  - a run-time configuration S::config_type with a field table (for_each_field), a
//    validate() that throws grl::ParameterError, and the keys every scenario has (mode, seed,
//    work_dir, netconvert, sumo_options, warmup_steps, horizon, step_length);
//  - S::prepare_files(config): validates and writes the network (netconvert, cached by hash,
//    files.hpp), the routes and the .sumocfg;
//  - S::metrics_type (deriving from TrafficMetrics: the measures every scenario reports) and
//    S::reward_terms_type (its terms, `total` the weighted sum), each with a field table
//    for_each_metric / for_each_term naming the values a log writes;
//  - S::model<Backend>: the per-environment part that reads SUMO after each step and writes
//    the tensors (ScenarioModel below): the slot table, the edge rule, the action meaning,
//    the reward (team and per agent). Its rule-based baselines are its behaviour under
//    ControlMode::rule_based (SUMO steers the AVs).

#include <grl/graph/observation.hpp>
#include <grl/sumo/control_mode.hpp>
#include <grl/sumo/files.hpp>
#include <grl/sumo/metrics.hpp>

#include <Eigen/Core>

#include <concepts>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace grl::sumo {

/// The run-time keys every scenario configuration has (the environment template reads them).
template <class C>
concept ScenarioConfig = requires(const C& c) {
  { c.mode } -> std::convertible_to<ControlMode>;
  { c.seed } -> std::convertible_to<std::uint64_t>;
  { c.work_dir } -> std::convertible_to<std::string>;
  { c.netconvert } -> std::convertible_to<std::string>;
  { c.sumo_options } -> std::convertible_to<std::vector<std::string>>;
  { c.warmup_steps } -> std::convertible_to<int>;
  { c.horizon } -> std::convertible_to<int>;
  { c.step_length } -> std::convertible_to<double>;
  validate(c);
};

/// A scenario's static part (see the header comment).
template <class S>
concept Scenario =
    requires {
      typename S::config_type;
      typename S::metrics_type;
      typename S::reward_terms_type;
      typename S::slot_table_type;
      { S::name } -> std::convertible_to<std::string_view>;
      { S::num_nodes } -> std::convertible_to<int>;
      { S::num_features } -> std::convertible_to<int>;
      { S::num_actions } -> std::convertible_to<int>;
      { S::feature_names[0] } -> std::convertible_to<std::string_view>;
      { S::action_names[0] } -> std::convertible_to<std::string_view>;
      { S::no_op_action } -> std::convertible_to<int>;
    } &&
    S::feature_names.size() == static_cast<std::size_t>(S::num_features) &&
    S::action_names.size() == static_cast<std::size_t>(S::num_actions) && S::num_actions >= 2 &&
    S::no_op_action >= 0 && S::no_op_action < S::num_actions &&
    ScenarioConfig<typename S::config_type> && std::derived_from<typename S::metrics_type, TrafficMetrics> &&
    requires(const typename S::config_type& c, const typename S::reward_terms_type& t) {
      { S::prepare_files(c) } -> std::same_as<ScenarioFiles>;
      { t.total } -> std::convertible_to<double>;
    };

/// The per-environment part of scenario S on a back end: what ScenarioEnvironment calls.
///  read_geometry(files)        once, at the first reset: the built network's offsets
///  clear()                     a new episode: forget every slot
///  observe(config, metrics)    after every simulation step (warm-up too): read SUMO into the
///                              slot table, count events; returns the vehicles newly in collision
///  apply_actions(config, a, m) send the AVs' commands (throws std::invalid_argument naming a
///                              bad action); nothing when SUMO steers the AVs
///  build_observation(config, obs), reward(config, fresh_collisions),
///  agent_rewards(config, out)  the tensors and the reward after a step
///  count_agent_step(config, m) the per-agent-step measures (speeds, distances, lane changes)
///  done()                      every vehicle of the episode has departed and left
template <class M, class S>
concept ScenarioModel = requires(M& m, const M& cm, const typename S::config_type& c, typename S::metrics_type& metrics,
                                 const ScenarioFiles& files, const ActionVector<S::num_nodes>& actions,
                                 GraphObservation<S::num_nodes, S::num_features, float>& obs,
                                 Eigen::Array<double, S::num_nodes, 1>& rewards) {
  m.read_geometry(files);
  m.clear();
  { m.observe(c, metrics) } -> std::convertible_to<int>;
  m.apply_actions(c, actions, metrics);
  cm.build_observation(c, obs);
  { cm.reward(c, 0) } -> std::same_as<typename S::reward_terms_type>;
  cm.agent_rewards(c, rewards);
  cm.count_agent_step(c, metrics);
  { cm.done() } -> std::convertible_to<bool>;
  { cm.slots() } -> std::convertible_to<const typename S::slot_table_type&>;
  { cm.vehicle_id(0) } -> std::convertible_to<const std::string&>;
  { cm.simulation_step() } -> std::convertible_to<int>;
  { cm.events() } -> std::convertible_to<const StepEvents&>;
};

}  // namespace grl::sumo
