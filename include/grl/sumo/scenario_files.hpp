#pragma once
// Scenario files of the ramp scenario generated from the run-time values: nodes, edges and
// types (-> netconvert, cached by a hash of the inputs), routes and flows, sumocfg.

#include <grl/io/files.hpp>
#include <grl/io/hash.hpp>
#include <grl/sumo/config_check.hpp>
#include <grl/sumo/process.hpp>
#include <grl/sumo/ramp_config.hpp>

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

/// Where the generated files are.
struct ScenarioFiles {
  std::filesystem::path network;        ///< ramp.net.xml, in work_dir/net-<hash>/
  std::filesystem::path routes;         ///< ramp.rou.xml, in work_dir/scenario-<hash>/
  std::filesystem::path sumocfg;        ///< ramp.sumocfg, next to the routes
  std::uint64_t network_hash = 0;       ///< hash of the netconvert inputs
  bool network_from_cache = false;      ///< netconvert was not run: the hash matched
};

namespace detail {

inline std::string num(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

/// Atomic (temporary file + rename), so a concurrent reader never sees half a file.
inline void write_file(const std::filesystem::path& path, const std::string& text) {
  try {
    io::write_file_atomic(path, std::string_view(text));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("grl::sumo: ") + e.what() + " (work directory not writable?)");
  }
}

inline void make_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw std::runtime_error("grl::sumo: cannot create work directory '" + dir.string() +
                             "': " + (ec ? ec.message() : std::string("not a directory")));
  }
}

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

/// `text` as an XML attribute value: a path may hold any of & < > " '.
inline std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += ch;
    }
  }
  return out;
}

inline std::string sumocfg_xml(const RampScenarioConfig& c, const std::filesystem::path& net,
                               const std::filesystem::path& routes) {
  std::ostringstream s;
  s << "<configuration>\n"
    << "  <input>\n    <net-file value=\"" << xml_escape(net.string()) << "\"/>\n"
    << "    <route-files value=\"" << xml_escape(routes.string()) << "\"/>\n  </input>\n"
    << "  <time>\n    <begin value=\"0\"/>\n    <step-length value=\"" << num(c.step_length) << "\"/>\n  </time>\n"
    << "  <processing>\n    <time-to-teleport value=\"-1\"/>\n"
    << "    <collision.action value=\"warn\"/>\n"
    << "    <collision.check-junctions value=\"true\"/>\n  </processing>\n"
    << "  <report>\n    <no-step-log value=\"true\"/>\n    <no-warnings value=\"true\"/>\n"
    << "    <duration-log.disable value=\"true\"/>\n  </report>\n"
    << "</configuration>\n";
  return s.str();
}

}  // namespace detail

/// Generates (or reuses) the scenario files for `config` under config.work_dir.
/// netconvert runs only when no network with the same inputs is cached there.
inline ScenarioFiles prepare_scenario_files(const RampScenarioConfig& config, const ScenarioCounts& counts) {
  validate(config);
  namespace fs = std::filesystem;
  const fs::path root = fs::absolute(fs::path(config.work_dir));
  // validate() refuses a ',' in work_dir; the current directory may still bring one in.
  if (root.string().find(',') != std::string::npos) {
    throw std::invalid_argument("grl::sumo: the scenario directory '" + root.string() +
                                "' contains ','; SUMO and netconvert read their file options as comma-separated "
                                "lists: choose a work_dir (or working directory) without ','");
  }
  detail::make_dir(root);

  const std::string nod = detail::node_xml(config);
  const std::string edg = detail::edge_xml();
  const std::string typ = detail::type_xml(config, counts.num_lanes);
  const std::vector<std::string> net_options = {"--no-internal-links", "false", "--no-turnarounds", "true",
                                                "--xml-validation", "never", "--no-warnings", "true"};
  std::string net_key = "grl-ramp-net-v1\n" + nod + edg + typ;
  for (const auto& o : net_options) net_key += o + "\n";

  ScenarioFiles files;
  files.network_hash = io::fnv1a64(net_key);
  const fs::path net_dir = root / ("net-" + io::hex16(files.network_hash));
  files.network = net_dir / "ramp.net.xml";
  if (fs::exists(files.network)) {
    files.network_from_cache = true;
  } else {
    detail::make_dir(net_dir);
    detail::write_file(net_dir / "ramp.nod.xml", nod);
    detail::write_file(net_dir / "ramp.edg.xml", edg);
    detail::write_file(net_dir / "ramp.typ.xml", typ);
    const std::string tmp = io::temporary_path_for(files.network).string();
    std::vector<std::string> args = {"-n", (net_dir / "ramp.nod.xml").string(), "-e",
                                     (net_dir / "ramp.edg.xml").string(), "-t",
                                     (net_dir / "ramp.typ.xml").string()};
    args.insert(args.end(), net_options.begin(), net_options.end());
    args.insert(args.end(), {"-o", tmp});
    run_program(config.netconvert, args, net_dir / "netconvert.log");
    std::error_code ec;
    fs::rename(tmp, files.network, ec);
    if (ec) throw std::runtime_error("grl::sumo: cannot move '" + tmp + "' to '" + files.network.string() + "': " + ec.message());
  }

  const std::string rou = detail::routes_xml(config, counts);
  const fs::path run_dir = root / ("scenario-" + io::hex16(io::fnv1a64(rou + "step-length " + detail::num(config.step_length), files.network_hash)));
  detail::make_dir(run_dir);
  files.routes = run_dir / "ramp.rou.xml";
  files.sumocfg = run_dir / "ramp.sumocfg";
  detail::write_file(files.routes, rou);
  detail::write_file(files.sumocfg, detail::sumocfg_xml(config, files.network, files.routes));
  return files;
}

}  // namespace grl::sumo
