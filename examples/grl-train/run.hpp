#pragma once
// One run of grl-train: prepares the output directory (or reopens it to resume), then hands
// the configured algorithm to the training loop.

#include "config.hpp"
#include "episode_row.hpp"
#include "run_files.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>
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
  std::int64_t checkpoint_every = 10;
  bool quiet = false;
  bool force = false;
  std::vector<std::string> argv;
};

/// A new run: refuses to overwrite another run's results unless --force, then writes
/// config.json and meta.json. Called only after the configuration was validated.
inline void prepare_new_run(const TrainConfig& cfg, const RunOptions& opts) {
  namespace fs = std::filesystem;
  if (fs::exists(opts.out / "train.csv") && !opts.force)
    throw UsageError("'" + opts.out.string() + "' already holds a run (train.csv); use --resume " +
                     (opts.out / "checkpoint.grl").string() + " to continue it or --force to start afresh");
  fs::create_directories(opts.out);
  fs::remove(opts.out / done_marker);
  write_json_atomic(opts.out / "config.json", to_json(cfg));
  write_json_atomic(opts.out / "meta.json", make_meta(cfg, opts.argv));
}

/// A resumed run: records the resume in meta.json.
inline void prepare_resumed_run(const RunOptions& opts) {
  const auto meta_path = opts.out / "meta.json";
  ordered_json meta = read_json_file(meta_path);
  meta["resumed_at"].push_back(utc_now());
  write_json_atomic(meta_path, meta);
}

/// The whole run; returns the exit status.
inline int run(const TrainConfig& cfg, const RunOptions& opts) {
  if (opts.resume.empty())
    prepare_new_run(cfg, opts);
  else
    prepare_resumed_run(opts);
  throw std::runtime_error("grl-train: the training loop is not built yet");
}

}  // namespace grl::train
