#pragma once
// The small files of an output directory besides the metric logs and checkpoints:
// config.json (the effective configuration), meta.json (provenance) and `done` (written last,
// so a directory without it is an incomplete run: scripts/sweep relies on that).

#include "build_info.hpp"
#include "config.hpp"

#include <grl/io/files.hpp>
#include <grl/version.hpp>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace grl::train {

inline constexpr const char* done_marker = "done";

/// Now as ISO 8601 UTC ("2026-12-14T17:05:00Z").
inline std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

/// Where a run's SUMO files go: scenario.work_dir as config.json stores it, relative to the run
/// directory unless absolute, so a moved run (or one resumed from elsewhere) keeps them inside.
inline std::string resolve_work_dir(const std::filesystem::path& out, const std::string& work_dir) {
  const std::filesystem::path p(work_dir);
  return p.is_absolute() ? work_dir : (out / p).string();
}

inline void write_text_atomic(const std::filesystem::path& path, const std::string& text) {
  io::write_file_atomic(path, std::string_view(text));
}

inline void write_json_atomic(const std::filesystem::path& path, const ordered_json& j) {
  write_text_atomic(path, j.dump(2) + "\n");
}

inline ordered_json read_json_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open '" + path.string() + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return ordered_json::parse(ss.str());
  } catch (const std::exception& e) {
    throw std::runtime_error("'" + path.string() + "' is not valid JSON: " + e.what());
  }
}

/// meta.json for a new run. On resume the original is kept and the resume time appended.
/// `sumo_version` comes from the libsumo linked in; `num_av` is scripts/report's denominator
/// of the ramp's own-exit rate (-1: the scenario has no fixed AV count, and meta.json no key).
inline ordered_json make_meta(const TrainConfig& c, const std::vector<std::string>& argv,
                              const std::string& sumo_version, int num_av) {
  ordered_json m;
  m["grl_version"] = version_string;
  const std::string commit = git_commit();
  m["git_commit"] = commit.empty() ? ordered_json(nullptr) : ordered_json(commit);
  m["sumo_version"] = sumo_version.empty() ? ordered_json(nullptr) : ordered_json(sumo_version);
  m["algo"] = std::string(to_string(c.algo));
  m["preset"] = c.preset;
  m["seed"] = c.seed;
  m["scenario_name"] = std::string(scenario_name(c));
  if (num_av >= 0) m["num_av"] = num_av;
  // The build: timings of runs compare only between the same compiler and -march choice.
  // Ids as CMake spells them (CMAKE_CXX_COMPILER_ID); GRL_MARCH_NATIVE comes from
  // grl_fast_target (cmake/GrlTargetOptions.cmake), null when built some other way.
#if defined(__clang__)
  m["compiler"] = {{"id", "Clang"}, {"version", std::to_string(__clang_major__) + "." +
                                                    std::to_string(__clang_minor__) + "." +
                                                    std::to_string(__clang_patchlevel__)}};
#elif defined(__GNUC__)
  m["compiler"] = {{"id", "GNU"}, {"version", std::to_string(__GNUC__) + "." +
                                                  std::to_string(__GNUC_MINOR__) + "." +
                                                  std::to_string(__GNUC_PATCHLEVEL__)}};
#else
  m["compiler"] = nullptr;
#endif
#ifdef GRL_MARCH_NATIVE
  m["march_native"] = GRL_MARCH_NATIVE != 0;
#else
  m["march_native"] = nullptr;
#endif
  m["start_time"] = utc_now();
  m["command_line"] = argv;
  m["resumed_at"] = ordered_json::array();
  return m;
}

}  // namespace grl::train
