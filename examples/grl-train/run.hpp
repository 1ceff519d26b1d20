#pragma once
// One run of grl-train: prepares the output directory (or reopens it to resume), then hands
// the configured algorithm to the training loop.

#include "config.hpp"
#include "episode_row.hpp"
#include "agents.hpp"
#include "network_runs.hpp"
#include "progress.hpp"
#include "run_files.hpp"
#include "train_loop.hpp"

#include <grl/sumo/ramp_env.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace grl::train {

/// A command line that contradicts the state of the output directory (exit status 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  std::filesystem::path out = "grl-train-out";
  std::filesystem::path resume;  ///< empty: a new run
  std::int64_t checkpoint_every = 50;
  std::int64_t stop_after = 0;  ///< > 0: stop (with a checkpoint) after this many training episodes
  bool quiet = false;
  bool force = false;
  bool trajectories = false;  ///< test/eval episodes also write fcd.xml and actions.csv
  std::vector<std::string> argv;
};

/// A new run: refuses to overwrite another run's results unless --force, then writes
/// config.json and meta.json. Called only after the configuration was validated.
inline void prepare_new_run(const TrainConfig& cfg, const RunOptions& opts, int num_av,
                            const std::string& sumo_version) {
  namespace fs = std::filesystem;
  for (const char* log : {"train.csv", "test.csv"})
    if (fs::exists(opts.out / log) && !opts.force)
      throw UsageError("'" + opts.out.string() + "' already holds a run (" + log + "); use --resume " +
                       (opts.out / checkpoint_name).string() + " to continue it, another --out, or --force to start afresh");
  fs::create_directories(opts.out);
  // A previous run's files must not outlive it: a checkpoint left here would be resumed
  // (by scripts/sweep) against this run's logs.
  for (const char* f : {done_marker, checkpoint_name, "train.csv", "train.jsonl", "test.csv", "test.jsonl"})
    fs::remove(opts.out / f);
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

/// The environment grl-train runs: the paper's ramp scenario (20 HVs, 20 AVs, 3 lanes).
using Environment = sumo::RampEnvironment<sumo::PaperRampSizes>;

template <AgentNetwork Net>
int NetworkRuns<Net>::train(const TrainConfig& cfg, const RunOptions& opts) {
  Progress progress(Progress::detect(opts.quiet), cfg.episodes + cfg.test_episodes);
  return with_policy<Environment, Net>(cfg.algo, cfg.replay, [&]<class Policy>(std::type_identity<Policy>) {
    TrainLoop<Environment, Policy> loop(cfg, opts.out, opts.checkpoint_every, opts.stop_after, progress);
    loop.record_trajectories(opts.trajectories);
    if (opts.resume.empty()) {
      prepare_new_run(cfg, opts, Environment::num_av, libsumo::Simulation::getVersion().second);
    } else {
      loop.resume_from(opts.resume);  // before any file is touched: a bad checkpoint writes nothing
      prepare_resumed_run(cfg, opts);
    }
    return loop.run();
  });
}

template <AgentNetwork Net>
int NetworkRuns<Net>::eval(const TrainConfig& cfg, const RunOptions& opts, const std::filesystem::path& checkpoint) {
  Progress progress(Progress::detect(opts.quiet), cfg.test_episodes);
  return with_policy<Environment, Net>(cfg.algo, cfg.replay, [&]<class Policy>(std::type_identity<Policy>) {
    TrainLoop<Environment, Policy> loop(cfg, opts.out, 0, 0, progress);
    if (!checkpoint.empty()) loop.load_policy(checkpoint);  // before anything is written
    prepare_new_run(cfg, opts, Environment::num_av, libsumo::Simulation::getVersion().second);
    const auto meta_path = opts.out / "meta.json";
    ordered_json meta = read_json_file(meta_path);
    meta["evaluates"] =
        checkpoint.empty() ? ordered_json(nullptr) : ordered_json(std::filesystem::absolute(checkpoint).string());
    write_json_atomic(meta_path, meta);
    loop.record_trajectories(opts.trajectories);
    return loop.evaluate();
  });
}

/// The whole run; returns the exit status.
inline int run(const TrainConfig& cfg, const RunOptions& opts) {
  return with_agent_network(cfg, [&](auto net) { return NetworkRuns<decltype(net)::value>::train(cfg, opts); });
}

/// grl-train --eval: greedy episodes of a trained policy (loaded from `checkpoint`) or of a
/// baseline (no checkpoint) into a new output directory; the checkpoint's run is only read.
inline int run_eval(const TrainConfig& cfg, const RunOptions& opts, const std::filesystem::path& checkpoint) {
  namespace fs = std::filesystem;
  if (!checkpoint.empty()) {
    std::error_code ec;
    if (fs::equivalent(fs::absolute(opts.out), fs::absolute(checkpoint).parent_path(), ec))
      throw UsageError("--out '" + opts.out.string() + "' is the directory of the checkpoint's run; an evaluation "
                       "writes into a new directory and never touches the training run");
  }
  return with_agent_network(cfg,
                            [&](auto net) { return NetworkRuns<decltype(net)::value>::eval(cfg, opts, checkpoint); });
}

}  // namespace grl::train
