#pragma once
// grl-train started in the background, for tests that act on a run while it is going on
// (signals, a second writer, a file changed under it).

#include "run_program.hpp"

#include <doctest/doctest.h>

#include <grl/sumo/process.hpp>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

namespace grl_test {

/// Starts grl-train with `args` (argv[0] first), its stdout and stderr going to `log`.
inline pid_t spawn_grl_train(const std::vector<std::string>& args, const fs::path& log) {
  REQUIRE(!args.empty());
  return grl::sumo::spawn_logged(args.front(), {args.begin() + 1, args.end()}, log);
}

/// Waits (at most 60 s) until `csv` holds `rows` data rows.
inline void wait_for_rows(const fs::path& csv, std::size_t rows) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (lines_of(slurp(csv)).size() < rows + 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

}  // namespace grl_test
