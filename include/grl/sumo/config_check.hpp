#pragma once
// Validation of RampScenarioConfig before any file is written or simulation started.

#include <grl/sumo/ramp_config.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace grl::sumo {

namespace detail {
inline void require(bool ok, const char* field, double value, const char* expected) {
  if (!ok) {
    throw std::invalid_argument(std::string("grl::sumo: RampScenarioConfig::") + field + " = " +
                                std::to_string(value) + "; expected " + expected);
  }
}
}  // namespace detail

/// Throws std::invalid_argument naming the first bad value and what was expected.
inline void validate(const RampScenarioConfig& c) {
  using detail::require;
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(pos(c.highway_length), "highway_length", c.highway_length, "a positive length in m");
  require(pos(c.ramp_positions[0]), "ramp_positions[0]", c.ramp_positions[0], "> 0");
  require(c.ramp_positions[1] > c.ramp_positions[0], "ramp_positions[1]", c.ramp_positions[1],
          "> ramp_positions[0] (ramps in driving order)");
  require(c.ramp_positions[1] < c.highway_length, "ramp_positions[1]", c.ramp_positions[1],
          "< highway_length");
  require(pos(c.ramp_length), "ramp_length", c.ramp_length, "a positive length in m");
  require(pos(c.highway_speed_limit), "highway_speed_limit", c.highway_speed_limit, "> 0 m/s");
  require(pos(c.ramp_speed_limit), "ramp_speed_limit", c.ramp_speed_limit, "> 0 m/s");
  require(pos(c.hv_max_speed), "hv_max_speed", c.hv_max_speed, "> 0 m/s");
  require(pos(c.av_max_speed), "av_max_speed", c.av_max_speed, "> 0 m/s");
  require(pos(c.hv_inflow), "hv_inflow", c.hv_inflow, "> 0 veh/s");
  require(pos(c.av_inflow), "av_inflow", c.av_inflow, "> 0 veh/s");
  require(std::isfinite(c.sensing_range) && c.sensing_range >= 0.0, "sensing_range",
          c.sensing_range, ">= 0 m");
  for (double w : {c.weights.intention, c.weights.average_speed, c.weights.lane_change,
                   c.weights.collision}) {
    require(std::isfinite(w), "weights", w, "finite reward weights");
  }
  require(std::isfinite(c.agent_exit_bonus) && c.agent_exit_bonus >= 0.0, "agent_exit_bonus",
          c.agent_exit_bonus, "a finite reward >= 0");
  require(c.lane_change_window >= 0, "lane_change_window", c.lane_change_window, ">= 0 steps");
  require(c.warmup_steps >= 0, "warmup_steps", c.warmup_steps, ">= 0 steps");
  require(c.horizon > 0, "horizon", c.horizon, "> 0 steps");
  require(pos(c.step_length), "step_length", c.step_length, "> 0 s");
  require(c.hv_lane_change_mode >= 0 && c.hv_lane_change_mode < 4096, "hv_lane_change_mode",
          c.hv_lane_change_mode, "a SUMO lane-change bit field in [0, 4095]");
  require(c.av_rule_lane_change_mode >= 0 && c.av_rule_lane_change_mode < 4096,
          "av_rule_lane_change_mode", c.av_rule_lane_change_mode,
          "a SUMO lane-change bit field in [0, 4095]");
  if (c.work_dir.empty()) {
    throw std::invalid_argument("grl::sumo: RampScenarioConfig::work_dir is empty; expected a directory path");
  }
  if (c.netconvert.empty()) {
    throw std::invalid_argument("grl::sumo: RampScenarioConfig::netconvert is empty; expected a program name or path");
  }
}

}  // namespace grl::sumo
