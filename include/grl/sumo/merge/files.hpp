#pragma once
// Scenario files of the on-ramp merge generated from the run-time values: nodes, edges and
// connections (-> netconvert, cached by a hash of the inputs), vTypes and flows, sumocfg.

#include <grl/sumo/files.hpp>
#include <grl/sumo/merge/config.hpp>
#include <grl/sumo/merge/validate.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

namespace grl::sumo {

namespace detail {

/// The ramp approaches at this angle to the main road (shallow, as an on-ramp does) and runs
/// its last `merge_ramp_parallel_m` beside it, where the acceleration lane continues it: so
/// netconvert builds a junction of a few metres, not one as long as the roads' overlap.
inline constexpr double merge_ramp_angle_deg = 10.0;
inline constexpr double merge_ramp_parallel_m = 20.0;
inline constexpr double sumo_lane_width = 3.2;  // netconvert's default

/// The ramp's centre line: from its start node to beside the main road's right edge
/// (netconvert lays the lanes right of an edge's line), then along it to the merge node.
struct RampShape {
  double start_x, start_y, bend_x, end_x, y;
};

inline RampShape merge_ramp_shape(const MergeScenarioConfig& c, int main_lanes) {
  const double angle = merge_ramp_angle_deg * 3.14159265358979323846 / 180.0;
  const double slanted = c.ramp_length - merge_ramp_parallel_m;
  const double y = -sumo_lane_width * main_lanes;
  const double bend_x = c.in_length - merge_ramp_parallel_m;
  return {bend_x - slanted * std::cos(angle), y - slanted * std::sin(angle), bend_x, c.in_length, y};
}

inline std::string merge_node_xml(const MergeScenarioConfig& c, int main_lanes) {
  const double acc_end_x = c.in_length + c.acc_length;
  const RampShape r = merge_ramp_shape(c, main_lanes);
  std::ostringstream s;
  s << "<nodes>\n"
    << "  <node id=\"start\" x=\"0\" y=\"0\"/>\n"
    << "  <node id=\"merge\" x=\"" << num(c.in_length) << "\" y=\"0\"/>\n"
    << "  <node id=\"acc_end\" x=\"" << num(acc_end_x) << "\" y=\"0\"/>\n"
    << "  <node id=\"end\" x=\"" << num(acc_end_x + c.out_length) << "\" y=\"0\"/>\n"
    << "  <node id=\"ramp_start\" x=\"" << num(r.start_x) << "\" y=\"" << num(r.start_y) << "\"/>\n"
    << "</nodes>\n";
  return s.str();
}

inline std::string merge_edge_xml(const MergeScenarioConfig& c, int main_lanes) {
  std::ostringstream s;
  auto edge = [&](const char* id, const char* from, const char* to, int lanes, double speed) {
    s << "  <edge id=\"" << id << "\" from=\"" << from << "\" to=\"" << to << "\" numLanes=\"" << lanes
      << "\" speed=\"" << num(speed) << "\"";
  };
  s << "<edges>\n";
  edge("in", "start", "merge", main_lanes, c.main_speed_limit);
  s << "/>\n";
  edge("acc", "merge", "acc_end", main_lanes + 1, c.main_speed_limit);
  s << "/>\n";
  edge("out", "acc_end", "end", main_lanes, c.main_speed_limit);
  s << "/>\n";
  const RampShape r = merge_ramp_shape(c, main_lanes);
  edge("ramp", "ramp_start", "merge", 1, c.ramp_speed_limit);
  s << " shape=\"" << num(r.start_x) << "," << num(r.start_y) << " " << num(r.bend_x) << "," << num(r.y) << " "
    << num(r.end_x) << "," << num(r.y) << "\"/>\n";
  s << "</edges>\n";
  return s.str();
}

inline std::string merge_connection_xml(int main_lanes) {
  std::ostringstream s;
  s << "<connections>\n";
  for (int i = 0; i < main_lanes; ++i) {
    s << "  <connection from=\"in\" to=\"acc\" fromLane=\"" << i << "\" toLane=\"" << i + 1 << "\"/>\n";
  }
  s << "  <connection from=\"ramp\" to=\"acc\" fromLane=\"0\" toLane=\"0\"/>\n";
  for (int i = 0; i < main_lanes; ++i) {
    s << "  <connection from=\"acc\" to=\"out\" fromLane=\"" << i + 1 << "\" toLane=\"" << i << "\"/>\n";
  }
  s << "</connections>\n";
  return s.str();
}

inline std::string merge_routes_xml(const MergeScenarioConfig& c, const MergeCounts& n, int main_lanes) {
  std::ostringstream s;
  // IDM + LC2013 as the ramp scenario's vTypes; both types may drive the main road's limit.
  auto vtype = [&](const char* id, const char* color) {
    s << "  <vType id=\"" << id << "\" carFollowModel=\"IDM\" laneChangeModel=\"LC2013\" accel=\"2.6\" "
      << "decel=\"4.5\" sigma=\"0.5\" tau=\"1\" speedDev=\"0.1\" minGap=\"2.5\" maxSpeed=\""
      << num(c.main_speed_limit) << "\" color=\"" << color << "\"/>\n";
  };
  s << "<routes>\n";
  vtype("hv", "white");
  vtype("av", "red");
  s << "  <route id=\"main\" edges=\"in acc out\"/>\n"
    << "  <route id=\"ramp\" edges=\"ramp acc out\"/>\n";
  // A road's inflow split over its two types in proportion to their counts: both flows of a
  // road insert their last vehicle at about the same time. The AV flow starts half a road
  // headway later: two first vehicles departing together would put the second at speed 0.
  auto flow = [&](const char* id, const char* type, const char* route, double road_vph, int number, int road_total,
                  const char* depart_lane, double begin) {
    if (number == 0) return;
    s << "  <flow id=\"" << id << "\" type=\"" << type << "\" route=\"" << route << "\" begin=\"" << num(begin)
      << "\" vehsPerHour=\""
      << num(road_vph * number / road_total) << "\" number=\"" << number << "\" departLane=\"" << depart_lane
      << "\" departSpeed=\"max\"/>\n";
  };
  const int main_total = n.main_hv + n.main_av, ramp_total = n.ramp_hv + n.ramp_av;
  const double main_vph = effective_main_inflow(c) * main_lanes, ramp_vph = effective_ramp_inflow(c);
  // SUMO reads the routes in departure order: the flows are written sorted by begin.
  const double main_av_begin = 1800.0 / main_vph, ramp_av_begin = 1800.0 / ramp_vph;
  flow("main_hv", "hv", "main", main_vph, n.main_hv, main_total, "random", 0.0);
  flow("ramp_hv", "hv", "ramp", ramp_vph, n.ramp_hv, ramp_total, "0", 0.0);
  if (main_av_begin <= ramp_av_begin) {
    flow("main_av", "av", "main", main_vph, n.main_av, main_total, "random", main_av_begin);
    flow("ramp_av", "av", "ramp", ramp_vph, n.ramp_av, ramp_total, "0", ramp_av_begin);
  } else {
    flow("ramp_av", "av", "ramp", ramp_vph, n.ramp_av, ramp_total, "0", ramp_av_begin);
    flow("main_av", "av", "main", main_vph, n.main_av, main_total, "random", main_av_begin);
  }
  s << "</routes>\n";
  return s.str();
}

}  // namespace detail

/// Generates (or reuses) the merge's files for `config` under config.work_dir: netconvert
/// runs only when no network with the same inputs is cached there.
inline ScenarioFiles prepare_merge_files(const MergeScenarioConfig& config, int num_main, int num_ramp,
                                         int main_lanes) {
  validate(config);
  const std::filesystem::path root = scenario_root(config.work_dir);
  NetworkInputs net;
  net.files = {{"-n", ".nod.xml"}, {"-e", ".edg.xml"}, {"-x", ".con.xml"}};
  net.texts = {detail::merge_node_xml(config, main_lanes), detail::merge_edge_xml(config, main_lanes),
               detail::merge_connection_xml(main_lanes)};
  net.options = {"--no-internal-links", "false", "--no-turnarounds", "true",
                 "--xml-validation", "never", "--no-warnings", "true"};
  ScenarioFiles files;
  build_network(root, "merge", "grl-merge-net-v1", net, config.netconvert, files);
  const MergeCounts counts = merge_counts(num_main, num_ramp, config.av_share);
  write_run_files(root, "merge", detail::merge_routes_xml(config, counts, main_lanes), config.step_length, files);
  return files;
}

}  // namespace grl::sumo
