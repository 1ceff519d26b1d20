// grl-probe: the greedy action and Q-values of a trained grl-train agent on hand-built
// graphs of its scenario, to see whether what it learnt depends on the state: on the ramp one
// AV for every ramp, lane and a grid of positions; on the merge a ramp AV along the
// acceleration lane, alone and beside a main-road vehicle (whose state only the edge tells).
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
#include <stdexcept>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace {

using namespace grl::train;

/// The position of the node feature called `name` in scenario `S`'s layout.
template <class S>
constexpr int feature(std::string_view name) {
  for (std::size_t i = 0; i < S::feature_names.size(); ++i)
    if (S::feature_names[i] == name) return static_cast<int>(i);
  throw std::logic_error("grl-probe: scenario has no feature named " + std::string(name));
}

/// One hand-built state: a label and the graph, the probed AV in `slot`.
template <class Obs>
struct ProbeState {
  std::string label;
  Obs obs;
  int slot;
};

/// Ramp: one AV in slot num_hv (no other vehicle) for every ramp, lane and a grid of
/// positions: [v/vmax, x/L, lane one-hot, intention one-hot].
template <class Obs>
std::vector<ProbeState<Obs>> probe_states(std::type_identity<grl::sumo::RampScenarioConfig>, const TrainConfig& cfg) {
  using Env = entry_named<Scenarios, "ramp">::environment<grl::sumo::Libsumo>;
  using S = typename Env::scenario_type;
  const auto& c = scenario_config<grl::sumo::RampScenarioConfig>(cfg);
  std::vector<ProbeState<Obs>> out;
  for (int ramp = 0; ramp < 2; ++ramp)
    for (double x : {20.0, 100.0, 180.0, 220.0, 300.0, 380.0})
      for (int lane = 0; lane < Env::num_lanes; ++lane) {
        ProbeState<Obs> p{"", Obs{}, Env::num_hv};
        char label[64];
        std::snprintf(label, sizeof label, "ramp %d  x %5.0f m  lane %d", ramp + 1, x, lane);
        p.label = label;
        p.obs.features(p.slot, feature<S>("speed")) = 0.8f;
        p.obs.features(p.slot, feature<S>("x")) = static_cast<float>(x / c.highway_length);
        p.obs.features(p.slot, 2 + lane) = 1.0f;
        p.obs.features(p.slot, feature<S>("intention_through") + 1 + ramp) = 1.0f;
        p.obs.adjacency(p.slot, p.slot) = 1;
        p.obs.mask(p.slot) = 1;
        out.push_back(std::move(p));
      }
  return out;
}

/// Merge: one AV on the acceleration lane at a grid of distances to its end, alone and with
/// an HV beside it in the main road's right lane (joined by an edge: the AV's only way to know
/// of it). X from the configured lengths (the built road is a few metres shorter).
template <class Obs>
std::vector<ProbeState<Obs>> probe_states(std::type_identity<grl::sumo::MergeScenarioConfig>, const TrainConfig& cfg) {
  using S = typename entry_named<Scenarios, "merge">::scenario;
  const auto& c = scenario_config<grl::sumo::MergeScenarioConfig>(cfg);
  const double road = c.in_length + c.acc_length + c.out_length;
  std::vector<ProbeState<Obs>> out;
  for (const bool neighbour : {false, true})
    for (const double to_end : {0.9, 0.6, 0.3, 0.1}) {
      ProbeState<Obs> p{"", Obs{}, 0};
      const double x = c.in_length + (1.0 - to_end) * c.acc_length;
      char label[64];
      std::snprintf(label, sizeof label, "ramp AV %3.0f m before the end, %s", to_end * c.acc_length,
                    neighbour ? "HV beside" : "alone");
      p.label = label;
      auto& f = p.obs.features;
      f(0, feature<S>("speed")) = 0.6f;
      f(0, feature<S>("x")) = static_cast<float>(x / road);
      f(0, feature<S>("lane_acc")) = 1.0f;
      f(0, feature<S>("from_ramp")) = 1.0f;
      f(0, feature<S>("to_merge_end")) = static_cast<float>(to_end);
      f(0, feature<S>("is_av")) = 1.0f;
      p.obs.adjacency(0, 0) = 1;
      p.obs.mask(0) = 1;
      if (neighbour) {
        f(1, feature<S>("speed")) = 0.6f;
        f(1, feature<S>("x")) = static_cast<float>(x / road);
        f(1, feature<S>("lane_0")) = 1.0f;
        p.obs.adjacency(1, 1) = 1;
        p.obs.adjacency(0, 1) = p.obs.adjacency(1, 0) = 1;
      }
      out.push_back(std::move(p));
    }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"grl-probe: the greedy action and Q-values of a trained grl-train agent on hand-built "
               "graphs of its scenario (ramp or merge)"};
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
    return visit_entry<Scenarios>(cfg.scenario, [&]<class Entry>(std::type_identity<Entry>) {
      using Env = typename Entry::template environment<grl::sumo::Libsumo>;
      using S = typename Env::scenario_type;
      const auto probe = [&]<class Agent>(std::type_identity<Agent>) {
        if constexpr (requires { typename Agent::network_type; }) {
          Agent agent(cfg.agent);
          grl::load_checkpoint(agent, dir / checkpoint_name);
          // The network: the GCN's architecture (reference, self_loops), else the graph layer.
          const std::string_view network = graph_layer_name(cfg) == graph_layer_names[0] ? architecture_name(cfg)
                                                                                         : graph_layer_name(cfg);
          const auto states = probe_states<typename Agent::observation_type>(
              std::type_identity<typename Entry::config_type>{}, cfg);
          std::printf("%s on %s (%s, %s): %zu hand-built states\n", std::string(to_string(cfg.algo)).c_str(),
                      std::string(S::name).c_str(), cfg.preset.c_str(), std::string(network).c_str(), states.size());
          std::printf("%-44s %-9s", "state", "greedy");
          for (const auto a : S::action_names) std::printf(" %10s", ("Q(" + std::string(a) + ")").c_str());
          std::printf("\n");
          for (const auto& p : states) {
            const auto& q = agent.q_values(p.obs);
            int best = 0;
            for (int a = 1; a < S::num_actions; ++a)
              if (q(p.slot, a) > q(p.slot, best)) best = a;
            std::printf("%-44s %-9s", p.label.c_str(), std::string(S::action_names[static_cast<std::size_t>(best)]).c_str());
            for (int a = 0; a < S::num_actions; ++a) std::printf(" %10.3f", static_cast<double>(q(p.slot, a)));
            std::printf("\n");
          }
          return 0;
        } else {
          return 2;
        }
      };
      return visit_entry<Networks>(network_index(cfg), [&]<class Network>(std::type_identity<Network>) -> int {
        if constexpr (Network::serves(Entry::name))
          return with_policy<Env, Network>(cfg.algo, cfg.replay, probe);
        else  // the configuration's validation refuses the pair first
          throw std::logic_error("grl-probe: network '" + std::string(Network::name) + "' does not serve scenario '" +
                                 std::string(Entry::name) + "'");
      });
    });
  } catch (const grl::io::CheckpointError& e) {
    std::cerr << "grl-probe: " << e.what() << "\n";
    return 3;
  }
}
