// Agent and replay benchmarks: BM_Act/<agent> (one 40-node graph → actions),
// BM_Update/<agent> (one full update on batch 32: sampling, forward, targets, backward, Adam,
// target sync; d3qn_prioritized with prioritized replay), BM_Replay_Push, BM_Replay_Sample
// (counter bytes_per_transition), BM_Replay_Sample_NStep3 (the same with 3-step returns), BM_Replay_Prioritized_Sample (a
// stratified batch of 32 from the sum tree, loaded) and BM_Replay_Prioritized_Update (32 new
// priorities written back), both on a full ring of 4096.
// Run: grl-bench --benchmark_filter='BM_(Act|Update|Replay)' --benchmark_min_time=0.2

#include "fixtures.hpp"

#include <grl/replay/prioritized.hpp>
#include <grl/rl/agents.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <span>
#include <type_traits>
#include <vector>

namespace {

constexpr int N = grl_bench::ramp_slots;
constexpr int F = grl_bench::ramp_features;
using grl_bench::sensing_window_scenes;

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
void BM_Act(benchmark::State& state) {
  grl_bench::time_act<Agent>(state, forward_flops<Agent>());
}

// Target forward on s' (+ online on s' for Double), online forward on s, backward ≈ 2 forwards.
template <class Agent>
void BM_Update(benchmark::State& state) {
  const double forwards = Agent::target_rule::uses_online_next ? 5.0 : 4.0;
  grl_bench::time_update<Agent>(state, forwards * 32 * forward_flops<Agent>());
}

void BM_Replay_Push(benchmark::State& state) {
  grl::ReplayBuffer<N, F, float> buffer(4096);
  const auto obs = sensing_window_scenes(64, 3);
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
  const auto obs = sensing_window_scenes(64, 4);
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

/// A full ring of 4096 states in episodes of 200 steps (as BM_Update's), for the samplers.
grl::ReplayBuffer<N, F, float> full_ring(std::uint64_t seed) {
  grl::ReplayBuffer<N, F, float> buffer(4096);
  const auto obs = sensing_window_scenes(64, seed);
  const grl::ActionVector<N> a = grl::ActionVector<N>::Ones();
  for (std::size_t t = 0; t < 8192; ++t) {
    buffer.push(obs[t & 63], a, 1.0, obs[(t + 1) & 63], t % 200 == 199, false);
  }
  return buffer;
}

void BM_Replay_Sample_NStep3(benchmark::State& state) {
  const auto buffer = full_ring(6);
  grl::ReplaySample<N, F, float> sample(32);
  grl::Rng rng(5);
  for (auto _ : state) {
    buffer.sample(rng, sample, grl::NStep{3, 0.99});
    benchmark::DoNotOptimize(sample.agent_rewards.data());
  }
  state.SetItemsProcessed(state.iterations() * 32);
  state.counters["bytes_per_transition"] =
      static_cast<double>(grl::ReplayBuffer<N, F, float>::bytes_per_transition);
}

/// A prioritized sampler over `buffer` whose priorities are spread over two decades.
grl::PrioritizedSampler<N, F, float> spread_priorities(const grl::ReplayBuffer<N, F, float>& buffer) {
  grl::PrioritizedSampler<N, F, float> sampler(buffer.capacity(), grl::PriorityOptions{});
  grl::Rng rng(8);
  for (std::int64_t p = 0; p < buffer.stored_states(); ++p) {
    if (!buffer.has_transition(p)) continue;
    const std::int64_t position[1] = {p};
    const double error[1] = {std::pow(10.0, rng.uniform(-1.0, 1.0))};
    sampler.update_priorities(position, error);
  }
  return sampler;
}

void BM_Replay_Prioritized_Sample(benchmark::State& state) {
  const auto buffer = full_ring(7);
  const auto sampler = spread_priorities(buffer);
  grl::ReplaySample<N, F, float> sample(32);
  grl::Rng rng(5);
  std::int64_t step = 0;
  for (auto _ : state) {
    sampler.draw(buffer, rng, sample, step++);
    for (int i = 0; i < 32; ++i) buffer.load_sample(sample.indices[static_cast<std::size_t>(i)], sample, i);
    benchmark::DoNotOptimize(sample.weights.data());
  }
  state.SetItemsProcessed(state.iterations() * 32);
  state.counters["bytes_per_transition"] =
      static_cast<double>(grl::ReplayBuffer<N, F, float>::bytes_per_transition);
  state.counters["tree_levels"] = std::log2(static_cast<double>(sampler.tree().leaves()));
}

void BM_Replay_Prioritized_Update(benchmark::State& state) {
  const auto buffer = full_ring(7);
  auto sampler = spread_priorities(buffer);
  grl::ReplaySample<N, F, float> sample(32);
  grl::Rng rng(5);
  sampler.draw(buffer, rng, sample, 0);
  std::vector<double> errors(32);
  for (auto _ : state) {
    for (auto& e : errors) e = rng.uniform(0.1, 10.0);
    sampler.update_priorities(std::span<const std::int64_t>(sample.indices).first(32), errors);
    benchmark::DoNotOptimize(sampler.tree().total());
  }
  state.SetItemsProcessed(state.iterations() * 32);
  state.counters["tree_levels"] = std::log2(static_cast<double>(sampler.tree().leaves()));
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
  benchmark::RegisterBenchmark("BM_Update/d3qn_prioritized",
                               BM_Update<grl::D3QNAgent<N, F, 3, float, grl::ReferenceArchitecture, grl::PrioritizedReplay>>)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Replay_Push", BM_Replay_Push);
  benchmark::RegisterBenchmark("BM_Replay_Sample", BM_Replay_Sample)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Replay_Sample_NStep3", BM_Replay_Sample_NStep3)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Replay_Prioritized_Sample", BM_Replay_Prioritized_Sample)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Replay_Prioritized_Update", BM_Replay_Prioritized_Update)
      ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
