#pragma once
// The scenarios grl-train runs: one compile-time list, the second axis beside the networks
// (networks.hpp). An entry names the scenario (the `scenario_name` key, --scenario), its
// Scenario type (grl/sumo/scenario.hpp: sizes, configuration, model), the environment
// template over it (on a SUMO back end: libsumo for training, TraCI for --gui), and what
// grl-train offers on it: its presets' scenario values and its baselines.
// apps/CMakeLists.txt generates one translation unit per scenario and network from the names
// below.

#include "algos.hpp"
#include "entry_list.hpp"

#include <grl/sumo/merge/config.hpp>
#include <grl/sumo/merge/environment.hpp>
#include <grl/sumo/merge/sizes.hpp>
#include <grl/sumo/ramp/config.hpp>
#include <grl/sumo/ramp/environment.hpp>
#include <grl/sumo/ramp/sizes.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <tuple>
#include <vector>

namespace grl::train {

/// What grl-train knows of a scenario besides the library's Scenario: specialised per
/// scenario configuration type.
///  presets     the --preset values it has (the first is the default)
///  baselines   the baseline --algo values it runs
///  preset(p)   its configuration under preset p (one of presets)
///  test_seeds(p)  preset p's fixed test seeds (empty: derived from the run's seed)
///  tuned_test_mode  the tuned preset's test protocol
/// (the tuned preset's learning set-up is config.hpp's tune_learning, per configuration type)
template <class Config>
struct ScenarioOptions;

/// The tuned presets' test episodes: 20 SUMO seeds, the same traffic for every run of a
/// scenario and none a training episode's (validate_test_seeds checks it).
inline std::vector<std::uint64_t> tuned_test_seeds() {
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t s = 10'001; s <= 10'020; ++s) seeds.push_back(s);
  return seeds;
}

template <>
struct ScenarioOptions<sumo::RampScenarioConfig> {
  static constexpr std::array<std::string_view, 3> presets{"paper", "reference_code", "tuned"};
  static constexpr std::array<Algo, 5> baselines{Algo::rule, Algo::rule_reference, Algo::always_right, Algo::random,
                                                 Algo::passive};
  static sumo::RampScenarioConfig preset(std::string_view p) {
    if (p == "reference_code") return sumo::reference_code_preset();
    sumo::RampScenarioConfig c = sumo::paper_preset();
    // tuned: the paper's scenario with training-only terms in each AV's own reward share: an
    // exit bonus, and costs per lane change and per hard brake of its own that make
    // zig-zagging and cutting in costly (docs/experiments.md §11).
    if (p == "tuned") {
      c.agent_exit_bonus = 30.0;
      c.agent_lane_change_cost = 2.0;
      c.agent_hard_brake_cost = 5.0;
    }
    return c;
  }
  /// paper and reference_code test on seeds derived from the run's (their published tables).
  static std::vector<std::uint64_t> test_seeds(std::string_view p) {
    return p == "tuned" ? tuned_test_seeds() : std::vector<std::uint64_t>{};
  }
  /// tuned is judged under SUMO's safe-gap execution: rl_safe drops the requests SUMO would
  /// carry out safely and caps every lateral policy's exits (docs/experiments.md §3).
  static constexpr sumo::ControlMode tuned_test_mode = sumo::ControlMode::rl;
};

template <>
struct ScenarioOptions<sumo::MergeScenarioConfig> {
  static constexpr std::array<std::string_view, 2> presets{"paper", "tuned"};
  static constexpr std::array<Algo, 3> baselines{Algo::rule, Algo::passive, Algo::random};
  /// tuned: the AVs' lane-change mode 513, so a ramp AV merges by itself where the agent does
  /// not ask, and an agent step of 0.5 s, so γ = 0.9 looks 5 s ahead and "slower" asks for
  /// 4 m/s², no hard brake (docs/experiments.md §10.6); paper: the defaults.
  static sumo::MergeScenarioConfig preset(std::string_view p) {
    sumo::MergeScenarioConfig c;
    if (p == "tuned") {
      c.av_lane_change_mode = 513;
      c.step_length = 0.5;
    }
    return c;
  }
  /// paper: seeds derived from the run's.
  static std::vector<std::uint64_t> test_seeds(std::string_view p) {
    return p == "tuned" ? tuned_test_seeds() : std::vector<std::uint64_t>{};
  }
  /// The study's protocol so far (docs/experiments.md §10).
  static constexpr sumo::ControlMode tuned_test_mode = sumo::ControlMode::rl_safe;
};

template <FixedString Name, class Scenario, template <class Sizes, class Backend> class Environment>
struct ScenarioEntry {
  static constexpr std::string_view name = Name.view();
  static_assert(name.find('_') == std::string_view::npos,
                "a scenario's name has no '_': unit files are named <scenario>_<network>");
  using scenario = Scenario;
  using config_type = typename Scenario::config_type;
  using options = ScenarioOptions<config_type>;
  template <class Backend>
  using environment = Environment<typename Scenario::sizes_type, Backend>;
};

// clang-format off
using Scenarios = EntryList<
    ScenarioEntry<"ramp", sumo::RampScenario<sumo::PaperRampSizes>, sumo::RampEnvironment>,      // the paper's highway
    ScenarioEntry<"merge", sumo::MergeScenario<sumo::DefaultMergeSizes>, sumo::MergeEnvironment>>;  // an on-ramp merge
// clang-format on

/// The scenario names, in list order (the values of `scenario_name` / --scenario).
inline constexpr std::array<std::string_view, Scenarios::size> scenario_names = Scenarios::names;

namespace detail {
template <class List>
struct ConfigTuple;
template <class... Entries>
struct ConfigTuple<EntryList<Entries...>> {
  using type = std::tuple<typename Entries::config_type...>;
};
}  // namespace detail

/// One configuration per scenario of the list; a run uses the one its scenario_name chooses.
using ScenarioConfigs = typename detail::ConfigTuple<Scenarios>::type;

}  // namespace grl::train
