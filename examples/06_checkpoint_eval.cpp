// Example 06: save a checkpoint, load it into a fresh agent and evaluate greedily.
//
// Teaches: grl::save_checkpoint(agent, path) (rl/agent_checkpoint.hpp) writes one file
// (atomically: temp file + rename) holding the online and target weights, Adam's state, the
// random stream and the counters, under a shape signature of the network;
// grl::load_checkpoint(agent, path) restores it into an agent of the same type and checks the
// signature first, so loading into another network or target rule fails with a message
// saying what differs. Greedy evaluation is act(s, /*explore=*/false): it
// touches neither the random stream nor the counters.
//
// The program trains a Double DQN on the SUMO-free LeaderLaneEnv (see example 03), saves it
// in a folder of this run's own below the build tree (work_dir.hpp), loads it into a new
// agent, and checks that the loaded agent acts exactly like the saved one and reaches 90% of
// the optimal return (exit 1 otherwise). Then it shows the error for a checkpoint of another
// agent type.

#include "03_train_d3qn/leader_lane.hpp"  // FastParameters, run_episode (example 03)
#include "work_dir.hpp"

#include <grl/grl.hpp>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>

namespace {

using example::Env;
using example::N, example::F, example::A;
using Agent = grl::DoubleDQNAgent<N, F, A>;

// Greedy evaluation over `episodes` fixed seeds: total return / total optimal return. Also
// returns a fingerprint of the actions, to compare two agents' behaviour exactly.
double evaluate(Agent& agent, int episodes, std::uint64_t& fingerprint) {
  Env env;
  double total = 0, optimal = 0;
  fingerprint = 0;
  for (int e = 0; e < episodes; ++e) {
    const Env::observation_type* s = &env.reset(500'000 + static_cast<std::uint64_t>(e));
    for (bool over = false; !over;) {
      const Agent::actions_type a = agent.act(*s, /*explore=*/false);
      for (int n = 0; n < N; ++n) fingerprint = fingerprint * 31 + static_cast<std::uint64_t>(a(n));
      const grl::StepResult r = env.step(a);  // act() read *s before the step overwrites it
      total += r.reward;
      over = r.done || r.truncated;
      s = &env.observation();
    }
    optimal += env.optimal_return();
  }
  return total / optimal;
}

}  // namespace

int main() {
  const example::WorkDir work;  // save() does not create folders; this one exists
  const std::filesystem::path file = work.path() / "double_dqn.grl";

  Agent trained{example::FastParameters{}};
  Env env;
  for (std::uint64_t episode = 1; trained.steps() < 1500; ++episode)
    example::run_episode(trained, env, episode, /*learn=*/true);
  grl::save_checkpoint(trained, file);  // with_replay = false: weights, optimiser and counters only
  std::printf("saved %s (%ju bytes) after %lld steps\n  signature: %s\n", file.c_str(),
              static_cast<std::uintmax_t>(std::filesystem::file_size(file)),
              static_cast<long long>(trained.steps()), trained.shape_signature().c_str());

  Agent loaded{example::FastParameters{}};  // fresh weights from the same seed...
  grl::load_checkpoint(loaded, file);         // ...replaced by the checkpoint's
  std::uint64_t fp_trained = 0, fp_loaded = 0;
  const double ratio_trained = evaluate(trained, 100, fp_trained);
  const double ratio_loaded = evaluate(loaded, 100, fp_loaded);
  std::printf("greedy return / optimum over 100 episodes: saved agent %.1f%%, loaded agent "
              "%.1f%%; same actions: %s; loaded steps counter %lld\n",
              100 * ratio_trained, 100 * ratio_loaded, fp_trained == fp_loaded ? "yes" : "NO",
              static_cast<long long>(loaded.steps()));

  // A checkpoint only loads into the agent type that wrote it.
  try {
    grl::D3QNAgent<N, F, A> other{example::FastParameters{}};
    grl::load_checkpoint(other, file);
    std::printf("FAILED: a Double DQN checkpoint loaded into a D3QN\n");
    return 1;
  } catch (const std::exception& e) {
    std::printf("\nloading it into a D3QN fails as it should:\n  %s\n", e.what());
  }

  if (fp_trained != fp_loaded || ratio_loaded < 0.9 || loaded.steps() != trained.steps()) {
    std::printf("FAILED: expected identical behaviour and at least 90%% of the optimum\n");
    return 1;
  }
  std::printf("OK\n");
  return 0;
}
