#pragma once
// Rewrites a generated ramp.rou.xml so that SUMO misbehaves the way a broken scenario
// would: more vehicles of a flow than the adapter has slots for, or a flow it does not know.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace grl_test {

/// The flow `id`'s line gets `number` vehicles at one per second (3600 per hour).
inline void set_flow(const std::filesystem::path& routes, const std::string& id, int number) {
  std::ifstream in(routes);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string key = "<flow id=\"" + id + "\"";
  const auto at = text.find(key);
  if (at == std::string::npos) throw std::runtime_error("no flow '" + id + "' in " + routes.string());
  const auto end = text.find("/>", at);
  std::string line = text.substr(at, end - at);
  auto replace_attr = [&line](const std::string& attr, const std::string& value) {
    const auto a = line.find(attr + "=\"");
    const auto b = line.find('"', a + attr.size() + 2);
    line.replace(a, b - a + 1, attr + "=\"" + value + "\"");
  };
  replace_attr("vehsPerHour", "3600");
  replace_attr("number", std::to_string(number));
  text.replace(at, end - at, line);
  // Temp file + rename: a process reloading the scenario sees the old file or the new one.
  const auto tmp = routes.string() + ".tmp";
  std::ofstream(tmp) << text;
  std::filesystem::rename(tmp, routes);
}

}  // namespace grl_test
