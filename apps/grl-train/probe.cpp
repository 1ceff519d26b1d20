// grl-probe: the greedy action and Q-values of a trained grl-train agent on hand-built
// one-AV graphs of the ramp scenario (every ramp, lane and a grid of positions), to see
// whether what it learnt depends on the state.
//
//   grl-probe RUN_DIR        (RUN_DIR holds config.json and checkpoint.grl)
//
// Exit status: 0 printed, 1 unreadable run, 2 bad command line, 3 unusable checkpoint.

#include "agents.hpp"
#include "command_line.hpp"
#include "config.hpp"
#include "networks.hpp"
#include "scenarios.hpp"
#include "trainer_state.hpp"

#include <grl/io/checkpoint.hpp>
#include <grl/rl/agent_checkpoint.hpp>
#include <grl/sumo/libsumo_backend.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>

namespace {

using namespace grl::train;

/// The probe's states are the ramp's; its network is any entry of the list.
using Ramp = entry_named<Scenarios, "ramp">;
using Environment = Ramp::environment<grl::sumo::Libsumo>;

/// One AV in slot num_hv (no other vehicle): [v/vmax, x/L, lane one-hot, intention one-hot].
template <class Obs>
Obs one_av(const TrainConfig& cfg, int ramp, int lane, double x, double speed_share) {
  Obs s;
  const int slot = Environment::num_hv;
  s.features(slot, 0) = static_cast<float>(speed_share);
  s.features(slot, 1) = static_cast<float>(x / cfg.scenario.highway_length);
  s.features(slot, 2 + lane) = 1.0f;
  s.features(slot, 2 + Environment::num_lanes + 1 + ramp) = 1.0f;
  s.adjacency(slot, slot) = 1;
  s.mask(slot) = 1;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"grl-probe: the greedy action and Q-values of a trained grl-train agent on one-AV graphs "
               "of the ramp scenario"};
  std::string run_dir;
  app.add_option("RUN_DIR", run_dir, "A grl-train output directory (config.json and checkpoint.grl)")->required();
  if (const auto status = parse_command_line(app, argc, argv)) return *status;
  const std::filesystem::path dir = run_dir;
  TrainConfig cfg;
  try {
    std::ifstream in(dir / "config.json");
    if (!in) throw ConfigError("", "cannot open " + (dir / "config.json").string());
    std::stringstream text;
    text << in.rdbuf();
    const json file = parse_config_text(text.str(), (dir / "config.json").string());
    cfg = make_config(&file, {}, (dir / "sumo").string());
  } catch (const std::exception& e) {
    std::cerr << "grl-probe: " << e.what() << "\n";
    return 1;
  }
  if (is_baseline(cfg.algo)) {
    std::cerr << "grl-probe: " << to_string(cfg.algo) << " is a baseline: it has no Q-network\n";
    return 2;
  }
  try {
    const auto probe = [&]<class Agent>(std::type_identity<Agent>) {
      if constexpr (requires { typename Agent::network_type; }) {
        Agent agent(cfg.agent);
        grl::load_checkpoint(agent, dir / checkpoint_name);
        const char* names[] = {"left", "straight", "right"};
        // The network: the GCN's architecture (reference, self_loops), else the graph layer.
        const std::string_view network = graph_layer_name(cfg) == graph_layer_names[0] ? architecture_name(cfg)
                                                                                       : graph_layer_name(cfg);
        std::printf("%s (%s, %s): one AV, speed 0.8 v_max, no other vehicle\n", std::string(to_string(cfg.algo)).c_str(),
                    cfg.preset.c_str(), std::string(network).c_str());
        std::printf("ramp  x (m)  lane  greedy     Q(left)  Q(straight)  Q(right)\n");
        for (int ramp = 0; ramp < 2; ++ramp)
          for (double x : {20.0, 100.0, 180.0, 220.0, 300.0, 380.0})
            for (int lane = 0; lane < Environment::num_lanes; ++lane) {
              const auto s = one_av<typename Agent::observation_type>(cfg, ramp, lane, x, 0.8);
              const auto& q = agent.q_values(s);
              const int slot = Environment::num_hv;
              int best = 0;
              for (int a = 1; a < 3; ++a)
                if (q(slot, a) > q(slot, best)) best = a;
              std::printf("%4d  %5.0f  %4d  %-9s %8.3f  %11.3f  %8.3f\n", ramp + 1, x, lane, names[best],
                          static_cast<double>(q(slot, 0)), static_cast<double>(q(slot, 1)),
                          static_cast<double>(q(slot, 2)));
            }
        return 0;
      } else {
        return 2;
      }
    };
    return visit_entry<Networks>(network_index(cfg), [&]<class Network>(std::type_identity<Network>) {
      return with_policy<Environment, Network>(cfg.algo, cfg.replay, probe);
    });
  } catch (const grl::io::CheckpointError& e) {
    std::cerr << "grl-probe: " << e.what() << "\n";
    return 3;
  }
}
