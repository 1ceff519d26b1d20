#pragma once
// The definitions of Runs<Scenario, Network> (runs.hpp): the configured policy's training
// (new or resumed), --eval (with --gui in sumo-gui) and, for networks, --export
// (export_npz.hpp). Included only by the translation units apps/CMakeLists.txt generates, one
// per pair of the lists. The environments run on sumo::Switched: libsumo, or libtraci for
// sumo-gui, chosen when the simulation starts (sumo_backends.hpp provides the two).

#include "agents.hpp"
#include "config.hpp"
#include "export_network.hpp"
#include "progress.hpp"
#include "run_setup.hpp"
#include "runs.hpp"
#include "train_loop.hpp"

#include <grl/sumo/switched_backend.hpp>

#include <filesystem>
#include <type_traits>

namespace grl::train {

template <class Scenario, class Network>
int Runs<Scenario, Network>::train(const TrainConfig& cfg, const RunOptions& opts) {
  using Env = typename Scenario::template environment<sumo::Switched>;
  Progress progress(Progress::detect(opts.quiet), cfg.episodes + cfg.test_episodes);
  return with_policy<Env, Network>(cfg.algo, cfg.replay, [&]<class Policy>(std::type_identity<Policy>) {
    TrainLoop<Env, Policy> loop(cfg, opts.out, opts.checkpoint_every, opts.stop_after, progress);
    loop.record_trajectories(opts.trajectories);
    if (opts.resume.empty()) {
      prepare_new_run(cfg, opts, fixed_av_count<Env>(), sumo_version());
    } else {
      loop.resume_from(opts.resume);  // before any file is touched: a bad checkpoint writes nothing
      prepare_resumed_run(cfg, opts);
    }
    return loop.run();
  });
}

template <class Scenario, class Network>
int Runs<Scenario, Network>::eval(const TrainConfig& cfg, const RunOptions& opts,
                                  const std::filesystem::path& checkpoint) {
  using Env = typename Scenario::template environment<sumo::Switched>;
  return with_policy<Env, Network>(cfg.algo, cfg.replay, [&]<class Policy>(std::type_identity<Policy>) {
    return evaluate_policy<Env, Policy>(cfg, opts, checkpoint, sumo_version(), sumo::SimulatorOptions{.gui = opts.gui});
  });
}

template <class Scenario, class Network>
void Runs<Scenario, Network>::export_network(const TrainConfig& cfg, const io::CheckpointReader& reader,
                                             const std::filesystem::path& checkpoint,
                                             const std::filesystem::path& config_path,
                                             const std::filesystem::path& npz, bool quiet) {
  using Env = typename Scenario::template environment<sumo::Switched>;
  if constexpr (std::is_same_v<Network, BaselineEntry>) {
    throw std::logic_error("export_network: a baseline has no network");  // export_npz refuses baselines first
  } else {
    with_policy<Env, Network>(cfg.algo, cfg.replay, [&]<class Agent>(std::type_identity<Agent>) {
      export_agent_network<typename Scenario::scenario, Agent>(cfg, reader, checkpoint, config_path, npz, quiet);
    });
  }
}

}  // namespace grl::train
