#pragma once
// What every grl-train run does around the loop, for any back end: the output directory of a
// new or resumed run, and an evaluation's whole course. Free of SUMO's headers.

#include "config.hpp"
#include "progress.hpp"
#include "run_options.hpp"
#include "run_files.hpp"
#include "train_loop.hpp"

#include <grl/sumo/backend.hpp>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace grl::train {

/// Data rows of a CSV log (its lines after the header); 0 when it does not exist.
inline std::size_t logged_rows(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) lines += line.empty() ? 0 : 1;
  return lines > 0 ? lines - 1 : 0;
}

/// Removes what an earlier run left in `out`: its logs, checkpoint (and the temporary file of
/// a checkpoint write it did not finish), `done` and trajectory folders. Only these: --force
/// on a directory that also holds other things must not take them along.
inline void clear_run_outputs(const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  for (const char* f : {done_marker, checkpoint_name, "train.csv", "train.jsonl", "test.csv", "test.jsonl"})
    fs::remove(out / f);
  const std::string tmp_prefix = std::string(checkpoint_name) + ".tmp";
  std::vector<fs::path> old;
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    const bool trajectory = name.rfind("episode-", 0) == 0 && name.size() > 8 &&
                            name.find_first_not_of("0123456789", 8) == std::string::npos && e.is_directory();
    if (trajectory || name.rfind(tmp_prefix, 0) == 0) old.push_back(e.path());
  }
  for (const auto& p : old) fs::remove_all(p);
}

/// A new run: refuses to overwrite another run's results unless --force, then writes
/// config.json and meta.json. Called only after the configuration was validated. An attempt
/// that logged no episode (e.g. SUMO refused the scenario) holds nothing to lose: it is
/// started again without --force.
inline void prepare_new_run(const TrainConfig& cfg, const RunOptions& opts, int num_av,
                            const std::string& sumo_version) {
  namespace fs = std::filesystem;
  const fs::path checkpoint = opts.out / checkpoint_name;
  for (const char* log : {"train.csv", "test.csv"}) {
    const std::size_t rows = logged_rows(opts.out / log);
    if (opts.force || (rows == 0 && !fs::exists(checkpoint))) continue;
    throw UsageError("'" + opts.out.string() + "' already holds a run (" + log + ": " + std::to_string(rows) +
                     " episodes); " +
                     (fs::exists(checkpoint) ? "use --resume " + checkpoint.string() + " to continue it, " : "") +
                     "choose another --out, or use --force to start afresh");
  }
  fs::create_directories(opts.out);
  // A previous run's files must not outlive it: a checkpoint left here would be resumed
  // (by scripts/sweep) against this run's logs.
  clear_run_outputs(opts.out);
  write_json_atomic(opts.out / "config.json", to_json(cfg));
  write_json_atomic(opts.out / "meta.json", make_meta(cfg, opts.argv, sumo_version, num_av));
}

/// A resumed run: records the resume in meta.json; config.json gets the episode counts,
/// which a resumed run may raise.
inline void prepare_resumed_run(const TrainConfig& cfg, const RunOptions& opts) {
  std::filesystem::remove(opts.out / done_marker);
  write_json_atomic(opts.out / "config.json", to_json(cfg));
  const auto meta_path = opts.out / "meta.json";
  ordered_json meta = read_json_file(meta_path);
  meta["resumed_at"].push_back(utc_now());
  write_json_atomic(meta_path, meta);
}

/// The AVs per episode of a scenario with a fixed count (the ramp), else -1.
template <class Env>
constexpr int fixed_av_count() {
  if constexpr (requires { Env::num_av; }) {
    return Env::num_av;
  } else {
    return -1;
  }
}

/// The course of --eval for policy `Policy` on environment `Env`: the checkpoint is loaded
/// (before anything is written), the new run's files prepared, the greedy episodes run.
template <class Env, class Policy>
int evaluate_policy(const TrainConfig& cfg, const RunOptions& opts, const std::filesystem::path& checkpoint,
                    const std::string& sumo_version, const sumo::SimulatorOptions& simulator) {
  Progress progress(Progress::detect(opts.quiet), cfg.test_episodes);
  TrainLoop<Env, Policy> loop(cfg, opts.out, 0, 0, progress);
  if (!checkpoint.empty()) loop.load_policy(checkpoint);
  prepare_new_run(cfg, opts, fixed_av_count<Env>(), sumo_version);
  const auto meta_path = opts.out / "meta.json";
  ordered_json meta = read_json_file(meta_path);
  meta["evaluates"] =
      checkpoint.empty() ? ordered_json(nullptr) : ordered_json(std::filesystem::absolute(checkpoint).string());
  if (simulator.gui) meta["simulator"] = "sumo-gui";
  write_json_atomic(meta_path, meta);
  loop.record_trajectories(opts.trajectories);
  loop.use_simulator(simulator);
  return loop.evaluate();
}

}  // namespace grl::train
