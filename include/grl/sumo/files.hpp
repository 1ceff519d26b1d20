#pragma once
// The files every scenario generates from its run-time values: a network that netconvert
// builds once per set of inputs (cached by their hash), and per run the routes and a
// .sumocfg with the options grl relies on (warn on collisions and count them, no teleports).

#include <grl/io/files.hpp>
#include <grl/io/hash.hpp>
#include <grl/sumo/process.hpp>

#include <cstdint>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace grl::sumo {

/// Where the generated files are.
struct ScenarioFiles {
  std::filesystem::path network;        ///< <name>.net.xml, in work_dir/net-<hash>/
  std::filesystem::path routes;         ///< <name>.rou.xml, in work_dir/scenario-<hash>/
  std::filesystem::path sumocfg;        ///< <name>.sumocfg, next to the routes
  std::uint64_t network_hash = 0;       ///< hash of the netconvert inputs
  bool network_from_cache = false;      ///< netconvert was not run: the hash matched
};

/// netconvert's inputs: plain-XML files by their option ("-n", "-e", "-t", "-x") and text.
struct NetworkInputs {
  std::vector<std::pair<std::string, std::string>> files;  ///< {option, suffix} -> text below
  std::vector<std::string> texts;
  std::vector<std::string> options;  ///< more netconvert options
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

inline std::string sumocfg_xml(double step_length, const std::filesystem::path& net,
                               const std::filesystem::path& routes) {
  std::ostringstream s;
  s << "<configuration>\n"
    << "  <input>\n    <net-file value=\"" << xml_escape(net.string()) << "\"/>\n"
    << "    <route-files value=\"" << xml_escape(routes.string()) << "\"/>\n  </input>\n"
    << "  <time>\n    <begin value=\"0\"/>\n    <step-length value=\"" << num(step_length) << "\"/>\n  </time>\n"
    << "  <processing>\n    <time-to-teleport value=\"-1\"/>\n"
    << "    <collision.action value=\"warn\"/>\n"
    << "    <collision.check-junctions value=\"true\"/>\n  </processing>\n"
    << "  <report>\n    <no-step-log value=\"true\"/>\n    <no-warnings value=\"true\"/>\n"
    << "    <duration-log.disable value=\"true\"/>\n  </report>\n"
    << "</configuration>\n";
  return s.str();
}

}  // namespace detail

/// The absolute scenario directory `work_dir`, created; refused when it holds ',' (SUMO and
/// netconvert read their file options as comma-separated lists).
inline std::filesystem::path scenario_root(const std::string& work_dir) {
  const std::filesystem::path root = std::filesystem::absolute(std::filesystem::path(work_dir));
  if (root.string().find(',') != std::string::npos) {
    throw std::invalid_argument("grl::sumo: the scenario directory '" + root.string() +
                                "' contains ','; SUMO and netconvert read their file options as comma-separated "
                                "lists: choose a work_dir (or working directory) without ','");
  }
  detail::make_dir(root);
  return root;
}

/// Builds `<root>/net-<hash>/<name>.net.xml` from `inputs` with `netconvert`, or finds it
/// built: the hash covers `key_tag`, every input text and option. Fills files.network*.
inline void build_network(const std::filesystem::path& root, const std::string& name, const std::string& key_tag,
                          const NetworkInputs& inputs, const std::string& netconvert, ScenarioFiles& files) {
  namespace fs = std::filesystem;
  std::string key = key_tag + "\n";
  for (const auto& t : inputs.texts) key += t;
  for (const auto& o : inputs.options) key += o + "\n";
  files.network_hash = io::fnv1a64(key);
  const fs::path net_dir = root / ("net-" + io::hex16(files.network_hash));
  files.network = net_dir / (name + ".net.xml");
  if (fs::exists(files.network)) {
    files.network_from_cache = true;
    return;
  }
  detail::make_dir(net_dir);
  std::vector<std::string> args;
  for (std::size_t i = 0; i < inputs.files.size(); ++i) {
    const fs::path file = net_dir / (name + inputs.files[i].second);
    detail::write_file(file, inputs.texts.at(i));
    args.insert(args.end(), {inputs.files[i].first, file.string()});
  }
  const std::string tmp = io::temporary_path_for(files.network).string();
  args.insert(args.end(), inputs.options.begin(), inputs.options.end());
  args.insert(args.end(), {"-o", tmp});
  run_program(netconvert, args, net_dir / "netconvert.log");
  std::error_code ec;
  fs::rename(tmp, files.network, ec);
  if (ec) throw std::runtime_error("grl::sumo: cannot move '" + tmp + "' to '" + files.network.string() + "': " + ec.message());
}

/// Writes `<root>/scenario-<hash>/<name>.rou.xml` (`routes`) and `<name>.sumocfg` next to it,
/// the hash covering the routes, the step length and the network. Fills files.routes/sumocfg.
inline void write_run_files(const std::filesystem::path& root, const std::string& name, const std::string& routes,
                            double step_length, ScenarioFiles& files) {
  const std::filesystem::path run_dir =
      root / ("scenario-" + io::hex16(io::fnv1a64(routes + "step-length " + detail::num(step_length), files.network_hash)));
  detail::make_dir(run_dir);
  files.routes = run_dir / (name + ".rou.xml");
  files.sumocfg = run_dir / (name + ".sumocfg");
  detail::write_file(files.routes, routes);
  detail::write_file(files.sumocfg, detail::sumocfg_xml(step_length, files.network, files.routes));
}

}  // namespace grl::sumo
