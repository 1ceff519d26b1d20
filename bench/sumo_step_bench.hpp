#pragma once
// The step cost of a SUMO scenario's environment: the bare libsumo step (FullStep = false)
// against the adapter's full step (actions + Simulation::step + state, tensors, reward), same
// random AV actions, same seeds. Manual timing (steady_clock: ~20 ns a read; the thread CPU
// clock costs ~1.7 us a read here, too much next to a 50 us step); episode resets and action
// sampling are not timed. The full step also splits each step into libsumo's part and ours:
// env_over_sumo is their ratio on the very same steps, the figure least disturbed by other load.

#include <grl/env/environment.hpp>

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <system_error>
#include <utility>

namespace grl_bench {

inline double seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// A scenario files' folder: <name>-<pid> under the temp directory, removed at exit. Per
/// process, so two grl-bench runs at once (two build trees, two users) never share files.
struct SumoWorkDir {
  std::filesystem::path path;
  explicit SumoWorkDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);  // with this pid: a dead run's leftover
    std::filesystem::create_directories(path);
  }
  ~SumoWorkDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

template <class Env, bool FullStep>
void run_sumo_steps(benchmark::State& state, typename Env::config_type config) {
  Env env(std::move(config));  // one at a time: libsumo is one simulation per process
  std::mt19937 rng(1);
  typename Env::actions_type actions;
  std::uint64_t seed = 1;
  env.reset(seed);
  long episodes = 1;
  double ours = 0.0, sumo = 0.0, apply = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < Env::num_nodes; ++i) actions(i) = static_cast<std::int32_t>(rng() % Env::num_actions);
    grl::StepResult r;
    const double t0 = seconds();
    if constexpr (FullStep) env.apply_actions(actions);
    const double t1 = seconds();
    if constexpr (!FullStep) env.apply_actions(actions);  // untimed in the bare benchmark
    const double t2 = seconds();
    env.advance_simulation();
    const double t3 = seconds();
    if constexpr (FullStep) {
      r = env.finish_step();
      benchmark::DoNotOptimize(env.observation().features.data());
      const double t4 = seconds();
      ours += (t1 - t0) + (t4 - t3);
      apply += t1 - t0;
      sumo += t3 - t2;
      state.SetIterationTime((t1 - t0) + (t4 - t2));
    } else {
      state.SetIterationTime(t3 - t2);
      r = env.finish_step();
    }
    if (r.done || r.truncated) {
      env.reset(++seed);
      ++episodes;
    }
  }
  state.counters["episodes"] = static_cast<double>(episodes);
  if (FullStep && sumo > 0.0) {
    const auto n = static_cast<double>(state.iterations());
    state.counters["sumo_us"] = 1e6 * sumo / n;
    state.counters["ours_us"] = 1e6 * ours / n;
    state.counters["actions_us"] = 1e6 * apply / n;  // part of ours_us: the commands
    state.counters["env_over_sumo"] = (sumo + ours) / sumo;
  }
}

}  // namespace grl_bench
