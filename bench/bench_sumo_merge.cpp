// The merge scenario's step cost at medium density: the bare libsumo step (BM_MergeSumoStep)
// against the adapter's full step (BM_MergeEnvStep), timed as sumo_step_bench.hpp says.
#include "sumo_step_bench.hpp"

#include <grl/sumo.hpp>

namespace {

using Env = grl::sumo::DefaultMergeEnvironment;

grl::sumo::MergeScenarioConfig bench_config() {
  static const grl_bench::SumoWorkDir work("grl-bench-merge");  // one for all benchmarks: the network is generated once
  grl::sumo::MergeScenarioConfig c;
  c.work_dir = work.path.string();
  return c;
}

void BM_MergeSumoStep(benchmark::State& state) { grl_bench::run_sumo_steps<Env, false>(state, bench_config()); }
void BM_MergeEnvStep(benchmark::State& state) { grl_bench::run_sumo_steps<Env, true>(state, bench_config()); }

}  // namespace

BENCHMARK(BM_MergeSumoStep)->UseManualTime()->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_MergeEnvStep)->UseManualTime()->Unit(benchmark::kMicrosecond)->MinTime(2.0);
