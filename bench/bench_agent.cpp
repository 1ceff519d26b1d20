// Agent and replay benchmarks: BM_Act/<agent> (one 40-node graph → actions),
// BM_Update/<agent> (one full update on batch 32: sampling, forward, targets, backward, Adam,
// target sync), BM_Replay_Push, BM_Replay_Sample (counter bytes_per_transition).
// Run: grl-bench --benchmark_filter='BM_(Act|Update|Replay)' --benchmark_min_time=0.2

#include <grl/rl/agents.hpp>

#include <benchmark/benchmark.h>

#include <vector>

namespace {

constexpr int N = 40;
constexpr int F = 8;
using Obs = grl::GraphObservation<N, F, float>;

/// A ramp-like scene: 20 HVs (slots 0..19) and 20 AVs (20..39) all present, every AV–AV
/// pair linked (the paper's assumption), AV–HV links within a sensing window.
Obs ramp_like_observation(grl::Rng& rng) {
  Obs o;
  std::array<double, N> x{};
  for (int n = 0; n < N; ++n) {
    x[n] = rng.uniform01();
    o.features(n, 0) = static_cast<float>(rng.uniform01());
    o.features(n, 1) = static_cast<float>(x[n]);
    o.features(n, 2 + static_cast<int>(rng.below(3))) = 1.0f;
    if (n >= 20) o.features(n, 5 + static_cast<int>(rng.below(3))) = 1.0f;
    o.adjacency(n, n) = 1;
    o.mask(n) = n >= 20 ? 1 : 0;
  }
  for (int i = 20; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      const bool link = j >= 20 || std::abs(x[i] - x[j]) < 0.04;  // 20 m of a 500 m road
      if (link && i != j) o.adjacency(i, j) = o.adjacency(j, i) = 1;
    }
  }
  return o;
}

std::vector<Obs> scenes(int count, std::uint64_t seed) {
  grl::Rng rng(seed);
  std::vector<Obs> out;
  for (int i = 0; i < count; ++i) out.push_back(ramp_like_observation(rng));
  return out;
}

/// FLOP of one forward of the reference network over one 40-node graph with dense
/// aggregation (per node: encoder 8→32→32, GCN 32→32 + Â row, FC 32→32, policy 64→32→32,
/// head 32→A(+1)): ≈ 0.62 MFLOP (docs/architecture.md).
template <class Agent>
double forward_flops() {
  constexpr bool dueling =
      std::is_same_v<typename Agent::network_type::head_type, grl::DuelingHead<3>>;
  const double per_node = 2.0 * (8 * 32 + 32 * 32 + 32 * 32 + N * 32 + 32 * 32 + 64 * 32 +
                                 32 * 32 + 32 * (dueling ? 4 : 3));
  return per_node * N;
}

template <class Agent>
grl::AgentParameters bench_parameters() {
  grl::AgentParameters p;
  p.replay_capacity = 4096;
  p.replay_start_size = 1'000'000'000;  // observe() never updates: the benchmark calls update()
  p.random_steps = 0;
  p.exploration = grl::ExplorationMode::joint;
  return p;
}

template <class Agent>
void BM_Act(benchmark::State& state) {
  Agent agent(bench_parameters<Agent>());
  const auto obs = scenes(16, 1);
  std::size_t i = 0;
  for (auto _ : state) {
    auto a = agent.act(obs[i++ & 15]);
    benchmark::DoNotOptimize(a);
  }
  state.counters["flops"] =
      benchmark::Counter(forward_flops<Agent>(), benchmark::Counter::kIsIterationInvariantRate);
}

template <class Agent>
void BM_Update(benchmark::State& state) {
  auto p = bench_parameters<Agent>();
  p.target_update_tau = 0.01;
  Agent agent(p);
  const auto obs = scenes(64, 2);
  grl::ActionVector<N> a = grl::ActionVector<N>::Ones();
  for (int t = 0; t < 2048; ++t) {
    const bool done = t % 200 == 199;
    agent.observe(obs[t & 63], a, 1.0, obs[(t + 1) & 63], grl::StepResult{1.0, done, false});
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(agent.update());
    agent.sync_target();
  }
  // target forward on s' (+ online on s' for Double), online forward on s, backward ≈ 2 forwards.
  const double forwards = Agent::target_rule::uses_online_next ? 5.0 : 4.0;
  state.counters["flops"] = benchmark::Counter(forwards * 32 * forward_flops<Agent>(),
                                               benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Replay_Push(benchmark::State& state) {
  grl::ReplayBuffer<N, F, float> buffer(4096);
  const auto obs = scenes(64, 3);
  const grl::ActionVector<N> a = grl::ActionVector<N>::Ones();
  std::size_t t = 0;
  for (; t < 8192; ++t) buffer.push(obs[t & 63], a, 1.0, obs[(t + 1) & 63], false, false);  // ring full
  for (auto _ : state) {
    buffer.push(obs[t & 63], a, 1.0, obs[(t + 1) & 63], false, false);
    ++t;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["bytes_per_transition"] =
      static_cast<double>(grl::ReplayBuffer<N, F, float>::bytes_per_transition);
}

void BM_Replay_Sample(benchmark::State& state) {
  grl::ReplayBuffer<N, F, float> buffer(4096);
  const auto obs = scenes(64, 4);
  const grl::ActionVector<N> a = grl::ActionVector<N>::Ones();
  for (std::size_t t = 0; t < 4096; ++t) buffer.push(obs[t & 63], a, 1.0, obs[(t + 1) & 63], false, false);
  grl::ReplaySample<N, F, float> sample(32);
  grl::Rng rng(5);
  for (auto _ : state) {
    buffer.sample(rng, sample);
    benchmark::DoNotOptimize(sample.rewards.data());
  }
  state.SetItemsProcessed(state.iterations() * 32);
  state.counters["bytes_per_transition"] =
      static_cast<double>(grl::ReplayBuffer<N, F, float>::bytes_per_transition);
}

const bool registered = [] {
  benchmark::RegisterBenchmark("BM_Act/dqn", BM_Act<grl::dqn>);
  benchmark::RegisterBenchmark("BM_Act/double_dqn", BM_Act<grl::double_dqn>);
  benchmark::RegisterBenchmark("BM_Act/dueling_dqn", BM_Act<grl::dueling_dqn>);
  benchmark::RegisterBenchmark("BM_Act/d3qn", BM_Act<grl::d3qn>);
  benchmark::RegisterBenchmark("BM_Update/dqn", BM_Update<grl::dqn>)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Update/double_dqn", BM_Update<grl::double_dqn>)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Update/dueling_dqn", BM_Update<grl::dueling_dqn>)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Update/d3qn", BM_Update<grl::d3qn>)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Replay_Push", BM_Replay_Push);
  benchmark::RegisterBenchmark("BM_Replay_Sample", BM_Replay_Sample)->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
