#pragma once
// One run of grl-train on libsumo: the configured algorithm's training (new or resumed) or
// --eval; what they share with the sumo-gui evaluation is in run_setup.hpp.

#include "agents.hpp"
#include "config.hpp"
#include "gui_runs.hpp"
#include "network_runs.hpp"
#include "progress.hpp"
#include "run_setup.hpp"
#include "train_loop.hpp"

#include <grl/sumo/ramp_env.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace grl::train {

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
  return with_policy<Environment, Net>(cfg.algo, cfg.replay, [&]<class Policy>(std::type_identity<Policy>) {
    return evaluate_policy<Environment, Policy>(cfg, opts, checkpoint, libsumo::Simulation::getVersion().second, {});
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
  // The GUI goes through TraCI (network_gui.cpp); libsumo and libtraci come from one SUMO.
  if (opts.gui) return run_eval_gui(cfg, opts, checkpoint, libsumo::Simulation::getVersion().second);
  return with_agent_network(cfg,
                            [&](auto net) { return NetworkRuns<decltype(net)::value>::eval(cfg, opts, checkpoint); });
}

}  // namespace grl::train
