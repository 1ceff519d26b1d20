#pragma once
// The applications' command-line parse: CLI11's --help and errors end the program with the
// exit statuses grl's programs share (0 after --help, 2 for a bad command line).

#include <CLI/CLI.hpp>

#include <optional>

namespace grl::train {

/// Parses argv into `app`; returns the exit status when the program is to end here.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  return std::nullopt;
}

}  // namespace grl::train
