#pragma once
// Scenario files of the ramp scenario generated from the run-time values: nodes, edges and
// types (-> netconvert, cached by a hash of the inputs), routes and flows, sumocfg.

#include <grl/sumo/files.hpp>
#include <grl/sumo/ramp/config.hpp>
#include <grl/sumo/ramp/validate.hpp>

#include <cstdint>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace grl::sumo {

/// Counts that shape the files (the adapter's compile-time sizes).
struct ScenarioCounts {
  int num_hv = 20;
  int num_av_per_ramp = 10;
  int num_lanes = 3;
};

namespace detail {

inline std::string node_xml(const RampScenarioConfig& c) {
  const double d = c.ramp_length * 0.70710678118654752;  // the ramps leave at -45 degrees
  std::ostringstream s;
  s << "<nodes>\n";
  const double xs[4] = {0.0, c.ramp_positions[0], c.ramp_positions[1], c.highway_length};
  for (int i = 0; i < 4; ++i) {
    s << "  <node id=\"highway_" << i << "\" x=\"" << num(xs[i]) << "\" y=\"0\" radius=\"10\"/>\n";
  }
  for (int r = 0; r < 2; ++r) {
    s << "  <node id=\"off_ramp_" << r << "\" x=\"" << num(c.ramp_positions[static_cast<std::size_t>(r)] + d)
      << "\" y=\"" << num(-d) << "\" radius=\"10\"/>\n";
  }
  s << "</nodes>\n";
  return s.str();
}

inline std::string edge_xml() {
  return "<edges>\n"
         "  <edge id=\"highway_0\" from=\"highway_0\" to=\"highway_1\" type=\"highway\"/>\n"
         "  <edge id=\"highway_1\" from=\"highway_1\" to=\"highway_2\" type=\"highway\"/>\n"
         "  <edge id=\"highway_2\" from=\"highway_2\" to=\"highway_3\" type=\"highway\"/>\n"
         "  <edge id=\"off_ramp_0\" from=\"highway_1\" to=\"off_ramp_0\" type=\"off_ramp\"/>\n"
         "  <edge id=\"off_ramp_1\" from=\"highway_2\" to=\"off_ramp_1\" type=\"off_ramp\"/>\n"
         "</edges>\n";
}

inline std::string type_xml(const RampScenarioConfig& c, int lanes) {
  std::ostringstream s;
  s << "<types>\n"
    << "  <type id=\"highway\" numLanes=\"" << lanes << "\" speed=\"" << num(c.highway_speed_limit) << "\"/>\n"
    << "  <type id=\"off_ramp\" numLanes=\"1\" speed=\"" << num(c.ramp_speed_limit) << "\"/>\n"
    << "</types>\n";
  return s.str();
}

inline std::string routes_xml(const RampScenarioConfig& c, const ScenarioCounts& n) {
  std::ostringstream s;
  // Reference vTypes: IDM + LC2013; HVs keep a 5 m gap, AVs 1 m.
  auto vtype = [&](const char* id, double min_gap, double max_speed, const char* color) {
    s << "  <vType id=\"" << id << "\" carFollowModel=\"IDM\" laneChangeModel=\"LC2013\" accel=\"2.6\" "
      << "decel=\"4.5\" sigma=\"0.5\" tau=\"1\" speedDev=\"0.1\" minGap=\"" << num(min_gap)
      << "\" maxSpeed=\"" << num(max_speed) << "\" color=\"" << color << "\"/>\n";
  };
  s << "<routes>\n";
  vtype("hv", 5.0, c.hv_max_speed, "white");
  vtype("av_0", 1.0, c.av_max_speed, "red");
  vtype("av_1", 1.0, c.av_max_speed, "blue");
  s << "  <route id=\"through\" edges=\"highway_0 highway_1 highway_2\"/>\n"
    << "  <route id=\"exit_0\" edges=\"highway_0 off_ramp_0\"/>\n"
    << "  <route id=\"exit_1\" edges=\"highway_0 highway_1 off_ramp_1\"/>\n";
  auto flow = [&](const char* id, const char* route, double inflow, int number) {
    s << "  <flow id=\"" << id << "\" type=\"" << id << "\" route=\"" << route << "\" begin=\"1\" "
      << "vehsPerHour=\"" << num(inflow * 3600.0) << "\" number=\"" << number
      << "\" departLane=\"random\" departSpeed=\"random\"/>\n";
  };
  // Under RL the AVs start on the through route and the reference router sends them to their
  // ramp; the rule-based baseline has the ramp in the route from the start.
  const bool rule = c.mode == ControlMode::rule_based;
  flow("hv", "through", c.hv_inflow, n.num_hv);
  flow("av_0", rule ? "exit_0" : "through", c.av_inflow, n.num_av_per_ramp);
  flow("av_1", rule ? "exit_1" : "through", c.av_inflow, n.num_av_per_ramp);
  s << "</routes>\n";
  return s.str();
}

}  // namespace detail

/// Generates (or reuses) the scenario files for `config` under config.work_dir.
/// netconvert runs only when no network with the same inputs is cached there.
inline ScenarioFiles prepare_scenario_files(const RampScenarioConfig& config, const ScenarioCounts& counts) {
  validate(config);
  const std::filesystem::path root = scenario_root(config.work_dir);
  NetworkInputs net;
  net.files = {{"-n", ".nod.xml"}, {"-e", ".edg.xml"}, {"-t", ".typ.xml"}};
  net.texts = {detail::node_xml(config), detail::edge_xml(), detail::type_xml(config, counts.num_lanes)};
  net.options = {"--no-internal-links", "false", "--no-turnarounds", "true",
                 "--xml-validation", "never", "--no-warnings", "true"};
  ScenarioFiles files;
  build_network(root, "ramp", "grl-ramp-net-v1", net, config.netconvert, files);
  write_run_files(root, "ramp", detail::routes_xml(config, counts), config.step_length, files);
  return files;
}

}  // namespace grl::sumo
