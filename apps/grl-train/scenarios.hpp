#pragma once
// The scenarios grl-train runs: one compile-time list, the second axis beside the networks
// (networks.hpp). An entry names the scenario, its environment template (on a SUMO back end:
// libsumo for training, TraCI for --gui) and its compile-time sizes; apps/CMakeLists.txt
// generates one translation unit per scenario and network from the names below.

#include "entry_list.hpp"

#include <grl/sumo/ramp/environment.hpp>
#include <grl/sumo/ramp/sizes.hpp>

#include <string_view>

namespace grl::train {

template <FixedString Name, template <class Sizes, class Backend> class Environment, class Sizes>
struct ScenarioEntry {
  static constexpr std::string_view name = Name.view();
  using sizes = Sizes;
  template <class Backend>
  using environment = Environment<Sizes, Backend>;
};

// clang-format off
using Scenarios = EntryList<
    ScenarioEntry<"ramp", sumo::RampEnvironment, sumo::PaperRampSizes>>;  // the paper's highway
// clang-format on

}  // namespace grl::train
