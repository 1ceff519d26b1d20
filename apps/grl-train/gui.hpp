#pragma once
// What --gui needs before anything is written: an X display for sumo-gui and the program.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

namespace grl::train {

/// The first directory of PATH holding an executable `program`, or "" when none does.
inline std::filesystem::path find_on_path(std::string_view program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::string_view rest = path;
  while (!rest.empty()) {
    const auto colon = rest.find(':');
    const std::string_view dir = rest.substr(0, colon);
    const auto candidate = std::filesystem::path(dir.empty() ? "." : std::string(dir)) / std::string(program);
    std::error_code ec;  // an unreadable PATH entry is skipped, not an error
    if (::access(candidate.c_str(), X_OK) == 0 && std::filesystem::is_regular_file(candidate, ec)) return candidate;
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return {};
}

/// Why sumo-gui cannot run here ("" when it can): it needs an X display and sumo-gui on PATH.
inline std::string gui_unavailable_reason() {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0')
    return "--gui needs an X display for sumo-gui and DISPLAY is not set; on a machine without one run "
           "grl-train under xvfb-run (Debian package xvfb): xvfb-run -a grl-train --eval ... --gui";
  if (find_on_path("sumo-gui").empty())
    return "--gui runs sumo-gui, which is not on PATH (Debian: it is in the package sumo)";
  return {};
}

}  // namespace grl::train
