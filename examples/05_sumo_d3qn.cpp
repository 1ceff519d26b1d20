// Example 05: a short D3QN training run on the SUMO ramp scenario.
//
// Teaches: the paper's agent on the paper's environment is the loop of example 03 with other
// types: grl::D3QN (double target + dueling head on the reference network, N = 40 slots,
// F = 8 features, A = 3 actions) and grl::sumo::PaperRampEnvironment in ControlMode::rl
// (AV lane changes come from the agent). One Q-network is shared by all AV slots; the reward
// is shared too. AgentParameters holds the paper's values; only the schedule is shortened
// here (the paper: 150 episodes, 20000 random steps, see grl-train for the full protocol).
// Per episode the program prints the return, the agent's statistics (updates, mean loss,
// average max-Q) and the task metrics; it exits 1 unless updates ran with finite losses.
// Scenario files are generated in a folder of this run's own below the build tree
// (work_dir.hpp).

#include "work_dir.hpp"

#include <grl/sumo.hpp>

#include <cmath>
#include <cstdio>

namespace {

using Env = grl::sumo::PaperRampEnvironment;
using Agent = grl::D3QN;
static_assert(Agent::num_nodes == Env::num_nodes && Agent::num_features == Env::num_features);

// The paper's values (Table III) with a short random phase and a small replay.
grl::AgentParameters short_run() {
  grl::AgentParameters p;  // lr 1e-4, γ 0.9, batch 32, update every 10, soft τ = 0.01, ε = 0.3
  p.random_steps = 500;
  p.replay_start_size = 200;
  p.replay_capacity = 20'000;
  p.target_update_interval = 100;
  p.seed = 5;
  return p;
}

}  // namespace

int main() {
  grl::sumo::RampScenarioConfig config = grl::sumo::paper_preset();
  config.mode = grl::sumo::ControlMode::rl;
  const example::WorkDir work;  // below the build tree; removed at the end
  config.work_dir = work.string();
  Env env(config);  // one libsumo simulation per process: one environment, reset per episode
  Agent agent(short_run());

  constexpr int episodes = 3;
  std::printf("%7s %6s %9s %8s %10s %9s %5s %5s %4s\n", "episode", "steps", "return", "updates",
              "mean loss", "average Q", "own", "wrong", "coll");
  bool ok = true;
  for (int e = 0; e < episodes; ++e) {
    Env::observation_type s = env.reset(/*seed=*/100 + e);  // a new SUMO seed each episode
    grl::StepResult r;
    do {
      const Agent::actions_type a = agent.act(s);  // explores: random phase, then ε-greedy
      r = env.step(a);
      agent.observe(s, a, r.reward, env.observation(), r);
      s = env.observation();
    } while (!r.done && !r.truncated);

    const grl::EpisodeStats stats = agent.take_episode_stats();
    const grl::sumo::EpisodeMetrics& m = env.metrics();
    std::printf("%7d %6lld %9.1f %8lld %10.4f %9.3f %5d %5d %4d\n", e + 1,
                static_cast<long long>(stats.steps), stats.total_reward,
                static_cast<long long>(stats.updates), stats.mean_loss, stats.average_q,
                m.own_ramp_exits, m.wrong_exits(), m.collisions);
    // The first episode may end inside the random phase; after it, every episode updates.
    if (e > 0) ok = ok && stats.updates > 0 && std::isfinite(stats.mean_loss);
  }
  std::printf("\n%lld agent steps, %lld updates; epsilon now %.2f\n",
              static_cast<long long>(agent.steps()), static_cast<long long>(agent.updates()),
              agent.epsilon());
  if (!ok) {
    std::printf("FAILED: expected updates with finite losses after the first episode\n");
    return 1;
  }
  std::printf("OK (a few episodes teach little: the paper trains 150; see grl-train)\n");
  return 0;
}
