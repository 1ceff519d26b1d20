#pragma once
// What grl-train does with one scenario and one network of its lists (scenarios.hpp,
// networks.hpp): train, --eval (in sumo-gui with --gui), --export (Runs, defined in run.hpp).
// Only declared here: each pair's code is compiled
// once, in a translation unit that apps/CMakeLists.txt generates from the two lists and that
// does nothing but instantiate the pair; every other unit sees these declarations only. The
// baselines are the entry BaselineEntry, compiled per scenario in the same way.

#include "build_info.hpp"
#include "config.hpp"
#include "networks.hpp"
#include "run_options.hpp"
#include "scenarios.hpp"

#include <grl/io/checkpoint.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <type_traits>

namespace grl::train {

/// On libsumo in this process, or on TraCI in sumo-gui for --eval --gui.
template <class Scenario, class Network>
struct Runs {
  /// A training run (new or resumed); returns the exit status.
  static int train(const TrainConfig& cfg, const RunOptions& opts);
  /// --eval of `checkpoint` (empty: a baseline) into opts.out, in sumo-gui with opts.gui;
  /// returns the exit status.
  static int eval(const TrainConfig& cfg, const RunOptions& opts, const std::filesystem::path& checkpoint);
  /// --export: the online network in `reader` as the .npz `npz` (export_npz.hpp; networks only).
  static void export_network(const TrainConfig& cfg, const io::CheckpointReader& reader,
                             const std::filesystem::path& checkpoint, const std::filesystem::path& config_path,
                             const std::filesystem::path& npz, bool quiet);
};

/// Calls `f(std::type_identity<Scenario>{}, std::type_identity<Network>{})` with the entries
/// `cfg` chooses: its scenario, and its network (BaselineEntry for a baseline algo).
template <class F>
decltype(auto) with_entries(const TrainConfig& cfg, F&& f) {
  return visit_entry<Scenarios>(cfg.scenario, [&]<class S>(std::type_identity<S> scenario) {
    if (is_baseline(cfg.algo)) return f(scenario, std::type_identity<BaselineEntry>{});
    return visit_entry<Networks>(network_index(cfg), [&]<class N>(std::type_identity<N> network) {
      if constexpr (N::serves(S::name)) {
        return f(scenario, network);
      } else {  // validate() refuses the pair first; no unit compiles it
        throw std::logic_error("grl-train: network '" + std::string(N::name) + "' does not serve scenario '" +
                               std::string(S::name) + "'");
        return decltype(f(scenario, network))();
      }
    });
  });
}

/// The whole training run; returns the exit status.
inline int run(const TrainConfig& cfg, const RunOptions& opts) {
  return with_entries(cfg, [&]<class S, class N>(std::type_identity<S>, std::type_identity<N>) {
    return Runs<S, N>::train(cfg, opts);
  });
}

/// Throws UsageError when --eval's `out` is the directory of `checkpoint`'s run: an evaluation
/// writes into a new directory and never touches the training run (its lock file included,
/// so this is checked before --out is locked).
inline void refuse_eval_into_its_run(const std::filesystem::path& out, const std::filesystem::path& checkpoint) {
  namespace fs = std::filesystem;
  if (checkpoint.empty()) return;
  std::error_code ec;
  if (fs::equivalent(fs::absolute(out), fs::absolute(checkpoint).parent_path(), ec))
    throw UsageError("--out '" + out.string() + "' is the directory of the checkpoint's run; an evaluation "
                     "writes into a new directory and never touches the training run");
}

/// grl-train --eval: greedy episodes of a trained policy (loaded from `checkpoint`) or of a
/// baseline (no checkpoint) into a new output directory; the checkpoint's run is only read.
inline int run_eval(const TrainConfig& cfg, const RunOptions& opts, const std::filesystem::path& checkpoint) {
  return with_entries(cfg, [&]<class S, class N>(std::type_identity<S>, std::type_identity<N>) {
    return Runs<S, N>::eval(cfg, opts, checkpoint);
  });
}

}  // namespace grl::train
