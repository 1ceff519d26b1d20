// The merge scenario's step cost: the bare libsumo step (BM_MergeSumoStep) against the
// adapter's full step (BM_MergeEnvStep: actions + Simulation::step + state, tensors, reward),
// same random AV actions, same seeds, medium density. Timed as bench_sumo.cpp times the ramp
// (steady_clock around each phase; resets and action sampling untimed); env_over_sumo is the
// ratio of the two parts on the very same steps.
#include <grl/sumo.hpp>

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <system_error>

namespace {

using Env = grl::sumo::DefaultMergeEnvironment;

double seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The scenario files' folder: grl-bench-merge-<pid> under the temp directory, removed at exit.
struct WorkDir {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("grl-bench-merge-" + std::to_string(::getpid()));
  WorkDir() {
    std::filesystem::remove_all(path);  // with this pid: a dead run's leftover
    std::filesystem::create_directories(path);
  }
  ~WorkDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

grl::sumo::MergeScenarioConfig bench_config() {
  static const WorkDir work;  // one for all benchmarks: the network is generated once
  grl::sumo::MergeScenarioConfig c;
  c.work_dir = work.path.string();
  return c;
}

template <bool FullStep>
void run_steps(benchmark::State& state) {
  Env env(bench_config());  // one at a time: libsumo is one simulation per process
  std::mt19937 rng(1);
  Env::actions_type actions;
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
    state.counters["actions_us"] = 1e6 * apply / n;  // part of ours_us: the lane-change and speed commands
    state.counters["env_over_sumo"] = (sumo + ours) / sumo;
  }
}

void BM_MergeSumoStep(benchmark::State& state) { run_steps<false>(state); }
void BM_MergeEnvStep(benchmark::State& state) { run_steps<true>(state); }

}  // namespace

BENCHMARK(BM_MergeSumoStep)->UseManualTime()->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_MergeEnvStep)->UseManualTime()->Unit(benchmark::kMicrosecond)->MinTime(2.0);
