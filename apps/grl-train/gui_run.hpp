#pragma once
// The definition of GuiRuns<Scenario, Network> (runs.hpp): --eval --gui on the TraCI back end,
// which runs sumo-gui as a child process. Included only by the generated gui units (SUMO's
// headers allow one API per unit, so these are apart from the libsumo ones). Only the greedy
// episodes of the policies are compiled here: act, never update.

#include "agents.hpp"
#include "run_setup.hpp"
#include "runs.hpp"

#include <grl/sumo/traci_backend.hpp>

#include <type_traits>

namespace grl::train {

template <class Scenario, class Network>
int GuiRuns<Scenario, Network>::eval(const TrainConfig& cfg, const RunOptions& opts,
                                     const std::filesystem::path& checkpoint) {
  using Env = typename Scenario::template environment<sumo::Traci>;
  return with_policy<Env, Network>(cfg.algo, cfg.replay, [&]<class Policy>(std::type_identity<Policy>) {
    return evaluate_policy<Env, Policy>(cfg, opts, checkpoint, sumo_version(), sumo::SimulatorOptions{.gui = true});
  });
}

}  // namespace grl::train
