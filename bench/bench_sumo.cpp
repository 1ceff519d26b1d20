// The ramp scenario's step cost: the bare libsumo step (BM_SumoStep) against the adapter's full
// step (BM_EnvStep: actions + Simulation::step + state, tensors, reward), same random AV
// actions, same seeds. Manual timing (steady_clock: ~20 ns a read; the thread CPU clock costs
// ~1.7 us a read here, too much next to a 50 us step); episode resets and action sampling are
// not timed. BM_EnvStep also splits each step into libsumo's part and ours: env_over_sumo is
// their ratio on the very same steps, the figure least disturbed by other load.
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

using Env = grl::sumo::PaperRampEnvironment;

double seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The scenario files' folder: grl-bench-sumo-<pid> under the temp directory, removed at exit.
/// Per process, so two grl-bench runs at once (two build trees, two users) never share files.
struct WorkDir {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("grl-bench-sumo-" + std::to_string(::getpid()));
  WorkDir() {
    std::filesystem::remove_all(path);  // with this pid: a dead run's leftover
    std::filesystem::create_directories(path);
  }
  ~WorkDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

grl::sumo::RampScenarioConfig bench_config() {
  static const WorkDir work;  // one for all benchmarks: the network is generated once
  auto c = grl::sumo::paper_preset();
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
    for (int i = 0; i < Env::num_nodes; ++i) actions(i) = static_cast<std::int32_t>(rng() % 3);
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
    state.counters["actions_us"] = 1e6 * apply / n;  // part of ours_us: the lane-change commands
    state.counters["env_over_sumo"] = (sumo + ours) / sumo;
  }
}

void BM_SumoStep(benchmark::State& state) { run_steps<false>(state); }
void BM_EnvStep(benchmark::State& state) { run_steps<true>(state); }

}  // namespace

BENCHMARK(BM_SumoStep)->UseManualTime()->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_EnvStep)->UseManualTime()->Unit(benchmark::kMicrosecond)->MinTime(2.0);
