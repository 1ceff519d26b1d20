// Soak: many short episodes in one process, the D3QN agent learning through them, and
// repeated environment teardown / restart, with resident memory measured after a warm-up.
// A leak of one small object per step or per reload shows up as steady growth here; the
// bounds are a few MB over hundreds of episodes (docs/reliability.md states the figures).
// Under AddressSanitizer RSS is dominated by the allocator's quarantine, so the bound is
// not asserted there; LeakSanitizer checks the same runs for leaks instead.

#include "scratch_dir.hpp"

#include <grl/rl/agents.hpp>
#include <grl/sumo.hpp>

#include <doctest/doctest.h>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

namespace {

using Env = grl::sumo::PaperRampEnvironment;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool rss_is_meaningful = false;
constexpr int soak_episodes = 60;  // leak checking only: keeps the sanitizer run near 10 s
#else
constexpr bool rss_is_meaningful = true;
constexpr int soak_episodes = 300;
#endif

/// Resident set size in bytes (/proc/self/statm, second field, in pages).
std::int64_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::int64_t size = 0, resident = 0;
  statm >> size >> resident;
  REQUIRE_MESSAGE(statm, "cannot read /proc/self/statm");
  return resident * static_cast<std::int64_t>(::sysconf(_SC_PAGESIZE));
}

/// Short episodes: 20 warm-up steps (vehicles enter from t = 1 s), 30 agent steps.
grl::sumo::RampScenarioConfig short_config() {
  auto c = grl::sumo::paper_preset();
  c.work_dir = grl_test::scratch_path("soak").string();
  c.warmup_steps = 20;
  c.horizon = 30;
  return c;
}

double mib(std::int64_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

}  // namespace

TEST_CASE("300 short episodes (60 under ASan) with a learning D3QN agent: resident memory grows < 4 MiB") {
  Env env(short_config());
  grl::AgentParameters p;
  p.batch_size = 32;
  p.replay_capacity = 1000;  // full after ~35 episodes: the ring then stops growing
  p.replay_start_size = 64;
  p.random_steps = 200;
  p.update_interval = 4;
  p.target_update_interval = 100;
  p.seed = 11;
  grl::D3QN agent(p);
  std::int64_t steps = 0;
  auto run_episodes = [&](int first, int count) {
    for (int e = first; e < first + count; ++e) {
      auto s = env.reset(static_cast<std::uint64_t>(e));
      for (;;) {
        const auto a = agent.act(s);
        const auto r = env.step(a);
        const auto& next = env.observation();
        agent.observe(s, a, r.reward, next, r);
        s = next;
        ++steps;
        if (r.done || r.truncated) break;
      }
      (void)agent.take_episode_stats();
    }
  };
  run_episodes(0, 60);  // warm-up: replay full, allocator pools and libsumo caches settled
  REQUIRE(agent.replay().stored_states() == p.replay_capacity);
  const std::int64_t before = resident_bytes();
  run_episodes(60, soak_episodes);
  const std::int64_t growth = resident_bytes() - before;
  MESSAGE(soak_episodes << " episodes (" << steps << " steps in all, " << agent.updates()
                           << " updates): RSS " << mib(before) << " MiB -> growth " << mib(growth) << " MiB");
  CHECK(agent.updates() > soak_episodes * 3);
  if (rss_is_meaningful) CHECK(growth < 4 * 1024 * 1024);
}

TEST_CASE("100 environment teardowns and restarts (libsumo close + start): resident memory grows < 8 MiB") {
  auto cycle = [](int i) {
    Env env(short_config());  // cached network: no netconvert after the first
    env.reset(static_cast<std::uint64_t>(i));
    for (int t = 0; t < 5; ++t) env.step(Env::actions_type::Ones());
  };
  for (int i = 0; i < 10; ++i) cycle(i);
  const std::int64_t before = resident_bytes();
  for (int i = 10; i < 110; ++i) cycle(i);
  const std::int64_t growth = resident_bytes() - before;
  MESSAGE("100 restarts: RSS " << mib(before) << " MiB -> growth " << mib(growth) << " MiB");
  if (rss_is_meaningful) CHECK(growth < 8 * 1024 * 1024);
}
