// Example 04: one SUMO ramp episode under the rule-based baseline, and the tensors of a step.
//
// Teaches: the libsumo adapter grl::sumo::RampEnvironment (link grl::sumo) is a
// GraphEnvironment like any other: reset(seed) runs SUMO's warm-up and returns the first
// observation, step(actions) advances 0.1 s and returns the shared reward. What the agent
// sees each step is a GraphObservation<40, 8>:
//   features  [v/vmax, x/L, lane one-hot(3), intention one-hot(3: through, ramp 1, ramp 2)]
//   adjacency self-loops, every AV-AV pair, AV-HV within 20 m (sensing range)
//   mask      1 on AV slots with a vehicle on the highway (the agents)
// Slots are stable for the episode: the k-th HV to depart is slot k, the k-th AV slot 20+k.
// In ControlMode::rule_based the AVs keep SUMO's LC2013 lane changing with their ramp in the
// route, so the actions passed to step() are ignored: this is the paper's baseline.
// Scenario files are generated in a folder of this run's own below the build tree
// (work_dir.hpp). Exit 1 unless the episode ends with every AV gone.

#include "work_dir.hpp"

#include <grl/sumo.hpp>

#include <cstdio>

namespace {

using Env = grl::sumo::PaperRampEnvironment;  // 20 HVs + 20 AVs, 3 lanes, F = 8

void print_tensors(const Env& env) {
  const Env::observation_type& obs = env.observation();
  const grl::sumo::RewardTerms& t = env.reward_terms();
  std::printf("Tensors after agent step %d (simulation step %d):\n", env.metrics().steps,
              env.simulation_step());
  std::printf("%4s %-8s %5s | %6s %6s | %s | %s | %4s\n", "slot", "vehicle", "kind", "v/vmax",
              "x/L", "lane 0 1 2", "int T R1 R2", "mask");
  for (int i = 0; i < Env::num_nodes; ++i) {
    if (obs.adjacency(i, i) == 0) continue;  // empty slot: zero row, no edges
    const auto f = obs.features.row(i);
    std::printf("%4d %-8s %5s | %6.3f %6.3f |     %g %g %g |      %g  %g  %g | %4d\n", i,
                env.vehicle_id(i).c_str(), i < Env::num_hv ? "HV" : "AV", f(0), f(1), f(2), f(3),
                f(4), f(5), f(6), f(7), obs.mask(i));
  }
  std::printf("Adjacency rows of the present slots (columns: slots 0..39, '#' = edge):\n");
  for (int i = 0; i < Env::num_nodes; ++i) {
    if (obs.adjacency(i, i) == 0) continue;
    std::printf("  %2d ", i);
    for (int j = 0; j < Env::num_nodes; ++j) std::printf("%c", obs.adjacency(i, j) ? '#' : '.');
    std::printf("  degree %d\n", obs.adjacency.row(i).cast<int>().sum());
  }
  std::printf("Reward terms: R_I %.3f, R_AS %.3f, P_LC %.0f, P_C %.0f -> R = %.3f\n\n",
              t.intention, t.average_speed, t.lane_change, t.collision, t.total);
}

}  // namespace

int main() {
  grl::sumo::RampScenarioConfig config = grl::sumo::paper_preset();
  config.mode = grl::sumo::ControlMode::rule_based;
  const example::WorkDir work;  // below the build tree; removed at the end
  config.work_dir = work.string();
  Env env(config);

  env.reset(/*seed=*/1);
  const Env::actions_type straight = Env::actions_type::Ones();  // ignored by rule_based
  grl::StepResult r;
  do {
    r = env.step(straight);
    if (env.metrics().steps == 150) print_tensors(env);
  } while (!r.done && !r.truncated);

  const grl::sumo::EpisodeMetrics& m = env.metrics();
  std::printf("Episode: %d agent steps (+%d warm-up), return %.1f, mean AV speed %.2f m/s\n",
              m.steps, config.warmup_steps, m.total_reward, m.mean_av_speed());
  std::printf("AVs: %d departed, %d took their own ramp, %d the wrong ramp, %d missed both; "
              "%d vehicles in collisions\n",
              m.departed_av, m.own_ramp_exits, m.wrong_ramp_exits, m.highway_end_exits,
              m.collisions);
  if (!r.done || m.departed_av != Env::num_av) {
    std::printf("FAILED: expected all %d AVs to depart and leave before the horizon\n",
                Env::num_av);
    return 1;
  }
  std::printf("OK\n");
  return 0;
}
