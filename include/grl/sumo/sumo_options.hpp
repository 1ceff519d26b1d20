#pragma once
// The SUMO options a scenario configuration's sumo_options may not give: those grl sets
// itself in every scenario's generated .sumocfg or at every load, and those that make SUMO
// wait, stop or count differently from what grl reads.

#include <grl/core/fields.hpp>

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace grl::sumo {

/// A SUMO option a configuration may not give in sumo_options, and why.
struct RefusedSumoOption {
  std::string_view name;
  std::string_view why;
};

/// The options grl sets itself (in the generated .sumocfg or at every load) and those that make SUMO
/// wait, stop or count differently from what grl reads. SUMO's short names and synonyms too.
inline constexpr std::array<RefusedSumoOption, 38> refused_sumo_options{{
    {"-c", "grl loads the .sumocfg it generates"},
    {"--configuration-file", "grl loads the .sumocfg it generates"},
    {"-n", "grl generates the network from the scenario's geometry keys"},
    {"--net-file", "grl generates the network from the scenario's geometry keys"},
    {"--net", "grl generates the network from the scenario's geometry keys"},
    {"-r", "grl generates the routes from the scenario's speeds and inflows"},
    {"--route-files", "grl generates the routes from the scenario's speeds and inflows"},
    {"--routes", "grl generates the routes from the scenario's speeds and inflows"},
    {"-b", "grl starts every episode at time 0"},
    {"--begin", "grl starts every episode at time 0"},
    {"-e", "an episode ends by scenario.horizon; SUMO ending first would fail the run"},
    {"--end", "an episode ends by scenario.horizon; SUMO ending first would fail the run"},
    {"--step-length", "grl sets it from scenario.step_length"},
    {"--seed", "grl seeds every episode from the run's seed (--seed)"},
    {"--random", "grl seeds every episode from the run's seed (--seed)"},
    {"-X", "grl loads with --xml-validation never"},
    {"--xml-validation", "grl loads with --xml-validation never"},
    {"--collision.action", "grl counts collisions with collision.action warn"},
    {"--collision.check-junctions", "grl counts collisions with junction checks on"},
    {"--time-to-teleport", "grl disables teleports (a teleported vehicle would leave its slot)"},
    {"--no-step-log", "grl sets it in the .sumocfg it generates"},
    {"-W", "grl sets it in the .sumocfg it generates"},
    {"--no-warnings", "grl sets it in the .sumocfg it generates"},
    {"--duration-log.disable", "grl sets it in the .sumocfg it generates"},
    {"--remote-port", "SUMO would wait for a TraCI client and the run hang"},
    {"--num-clients", "SUMO would wait for more TraCI clients and the run hang"},
    {"-C", "SUMO would save its configuration and exit instead of simulating"},
    {"--save-configuration", "SUMO would save its configuration and exit instead of simulating"},
    {"--save-template", "SUMO would save a template and exit instead of simulating"},
    {"--save-schema", "SUMO would save its schema and exit instead of simulating"},
    {"-?", "SUMO would print its help and exit instead of simulating"},
    {"--help", "SUMO would print its help and exit instead of simulating"},
    {"-V", "SUMO would print its version and exit instead of simulating"},
    {"--version", "SUMO would print its version and exit instead of simulating"},
    {"-S", "grl starts sumo-gui with --start"},
    {"--start", "grl starts sumo-gui with --start"},
    {"-Q", "grl starts sumo-gui with --quit-on-end"},
    {"--quit-on-end", "grl starts sumo-gui with --quit-on-end"},
}};

/// Why `option` (one element of sumo_options; "--name=value" counts as "--name") may not be
/// given, or "" when it may.
inline std::string_view refused_sumo_option(std::string_view option) {
  const std::string_view name = option.substr(0, option.find('='));
  for (const auto& r : refused_sumo_options)
    if (r.name == name) return r.why;
  return {};
}

/// What every scenario's validate() checks of the keys all scenarios have beyond their field
/// table: a work_dir without ',' and no refused sumo_options. Throws through `check`.
inline void validate_run_keys(const fields::RangeCheck& check, const std::string& work_dir,
                              const std::vector<std::string>& sumo_options) {
  if (work_dir.find(',') != std::string::npos) {
    check.fail("work_dir", "\"" + work_dir + "\"",
               "a directory path without ',' (SUMO and netconvert read their file options as comma-separated lists)");
  }
  for (std::size_t i = 0; i < sumo_options.size(); ++i) {
    if (const auto why = refused_sumo_option(sumo_options[i]); !why.empty()) {
      check.fail("sumo_options[" + std::to_string(i) + "]", "\"" + sumo_options[i] + "\"",
                 "another option (" + std::string(why) + ")");
    }
  }
}

}  // namespace grl::sumo
