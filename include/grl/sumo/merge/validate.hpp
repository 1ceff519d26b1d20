#pragma once
// Validation of MergeScenarioConfig before any file is written or simulation started: the
// field table's ranges, then what ties fields together and the modes the merge has.

#include <grl/core/fields.hpp>
#include <grl/sumo/merge/config.hpp>

#include <string>

namespace grl::sumo {

/// Throws grl::ParameterError (a std::invalid_argument) naming the first bad value and what
/// was expected.
inline void validate(const MergeScenarioConfig& c) {
  const fields::RangeCheck check("grl::sumo: MergeScenarioConfig");
  for_each_field(c, check);
  if (c.mode == ControlMode::rule_based_reference) {
    check.fail("mode", "rule_based_reference",
               "rl, rl_safe or rule_based (rule_based_reference is the ramp's reference-code baseline; the merge "
               "has no reference code)");
  }
  if (c.agent_share == MergeAgentShare::nearby && c.speed_term != MergeSpeedTerm::loss)
    check.fail("agent_share", "nearby",
               "even with speed_term=level (the zone's mean speed is no sum over vehicles to split by where they "
               "are), or speed_term=loss");
  validate_run_keys(check, c.work_dir, c.sumo_options);
}

}  // namespace grl::sumo
