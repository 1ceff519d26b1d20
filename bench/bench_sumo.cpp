// The ramp scenario's step cost: the bare libsumo step (BM_SumoStep) against the adapter's full
// step (BM_EnvStep), timed as sumo_step_bench.hpp says; BM_SwitchedEnvStep is the full step on
// the back end grl-train uses (grl::sumo::Switched over libsumo's table).
#include "sumo_step_bench.hpp"

#include <grl/sumo.hpp>
#include <grl/sumo/switched_backend.hpp>

namespace {

using Env = grl::sumo::PaperRampEnvironment;

grl::sumo::RampScenarioConfig bench_config() {
  static const grl_bench::SumoWorkDir work("grl-bench-sumo");  // one for all benchmarks: the network is generated once
  auto c = grl::sumo::paper_preset();
  c.work_dir = work.path.string();
  return c;
}

void BM_SumoStep(benchmark::State& state) { grl_bench::run_sumo_steps<Env, false>(state, bench_config()); }
void BM_EnvStep(benchmark::State& state) { grl_bench::run_sumo_steps<Env, true>(state, bench_config()); }
void BM_SwitchedEnvStep(benchmark::State& state) {
  using SwitchedEnv = grl::sumo::RampEnvironment<grl::sumo::PaperRampSizes, grl::sumo::Switched>;
  grl::sumo::Switched::provide(grl::sumo::calls_of<grl::sumo::Libsumo>());
  grl_bench::run_sumo_steps<SwitchedEnv, true>(state, bench_config());
}

}  // namespace

BENCHMARK(BM_SumoStep)->UseManualTime()->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_EnvStep)->UseManualTime()->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_SwitchedEnvStep)->UseManualTime()->Unit(benchmark::kMicrosecond)->MinTime(2.0);
