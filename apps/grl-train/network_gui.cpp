// grl-train --eval --gui: every policy's evaluation on the TraCI back end, which runs
// sumo-gui as a child process (gui_runs.hpp). Only the act path of the agents is compiled here.

#include "agents.hpp"
#include "gui_runs.hpp"
#include "network_runs.hpp"
#include "run_setup.hpp"

#include <grl/sumo/ramp_env_traci.hpp>

#include <type_traits>

namespace grl::train {

int run_eval_gui(const TrainConfig& cfg, const RunOptions& opts, const std::filesystem::path& checkpoint,
                 const std::string& sumo_version) {
  using GuiEnvironment = sumo::TraciRampEnvironment<sumo::PaperRampSizes>;
  return with_agent_network(cfg, [&](auto net) {
    return with_policy<GuiEnvironment, decltype(net)::value>(
        cfg.algo, cfg.replay, [&]<class Policy>(std::type_identity<Policy>) {
          return evaluate_policy<GuiEnvironment, Policy>(cfg, opts, checkpoint, sumo_version,
                                                         sumo::SimulatorOptions{.gui = true});
        });
  });
}

}  // namespace grl::train
