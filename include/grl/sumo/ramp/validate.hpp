#pragma once
// Validation of RampScenarioConfig before any file is written or simulation started: the
// field table's ranges, then what ties fields together.

#include <grl/sumo/ramp/config.hpp>
#include <grl/core/fields.hpp>

#include <string>

namespace grl::sumo {

/// Throws grl::ParameterError (a std::invalid_argument) naming the first bad value and what
/// was expected.
inline void validate(const RampScenarioConfig& c) {
  const fields::RangeCheck check("grl::sumo: RampScenarioConfig");
  for_each_field(c, check);
  const auto [r0, r1] = c.ramp_positions;
  if (!(r0 > 0.0 && r0 < r1 && r1 < c.highway_length)) {
    check.fail("ramp_positions", "[" + fields::format_number(r0) + ", " + fields::format_number(r1) + "]",
               "0 < first < second < highway_length (" + fields::format_number(c.highway_length) +
                   "): two ramps in driving order on the highway");
  }
  if (const double total = c.hv_inflow + 2.0 * c.av_inflow; total > max_flow_inflow) {
    check.fail("hv_inflow", fields::format_number(c.hv_inflow) + " (with av_inflow " + fields::format_number(c.av_inflow) + ")",
               "hv_inflow + 2 av_inflow (the two AV flows) <= " + fields::format_number(max_flow_inflow) +
                   " veh/s, the road's capacity (3 lanes x 1800 veh/h); here " + fields::format_number(total));
  }
  validate_run_keys(check, c.work_dir, c.sumo_options);
}

}  // namespace grl::sumo
