// The ramp scenario's episodes against a recording: every step's observation, reward, reward
// terms, per-AV rewards and command statuses, and the episode metrics, hashed per episode for
// four policies (rule, always_right, uniform random, a fixed greedy D3QN under rl_safe).
// The recording (data/ramp_episodes.txt) is what the environment produced before its code was
// moved onto the scenario template; any change in any value of any step changes a hash.
// GRL_RECORD_RAMP_EPISODES=FILE writes the recording instead of comparing (and fails, so a
// recording run is never mistaken for a passing one).
#include "sumo_test_support.hpp"

#include <grl/io/hash.hpp>

#include <doctest/doctest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using grl::sumo::ControlMode;
using grl_test::Env;

namespace {

/// FNV-1a over the bytes of every recorded value, in step order.
struct Digest {
  std::uint64_t h = 14695981039346656037ull;
  template <class T>
  void add(const T* p, std::size_t n) {
    const auto* b = reinterpret_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n * sizeof(T); ++i) {
      h ^= b[i];
      h *= 1099511628211ull;
    }
  }
  template <class T>
  void add(const T& v) {
    add(&v, 1);
  }
};

void add_step(Digest& d, const Env& env, const grl::StepResult& r) {
  const auto& o = env.observation();
  d.add(o.features.data(), static_cast<std::size_t>(o.features.size()));
  d.add(o.adjacency.data(), static_cast<std::size_t>(o.adjacency.size()));
  d.add(o.mask.data(), static_cast<std::size_t>(o.mask.size()));
  d.add(env.agent_rewards().data(), static_cast<std::size_t>(env.agent_rewards().size()));
  const auto& t = env.reward_terms();
  for (const double v : {t.intention, t.average_speed, t.lane_change, t.collision, t.total}) d.add(v);
  d.add(r.reward);
  d.add(static_cast<std::uint8_t>(r.done));
  d.add(static_cast<std::uint8_t>(r.truncated));
  for (const auto c : env.slots().command) d.add(static_cast<std::uint8_t>(c));
}

std::string metrics_line(const grl::sumo::EpisodeMetrics& m) {
  std::ostringstream s;
  s.precision(17);
  s << "steps " << m.steps << " departed " << m.departed_hv << " " << m.departed_av << " exits "
    << m.own_ramp_exits << " " << m.wrong_ramp_exits << " " << m.highway_end_exits << " collisions " << m.collisions
    << " reward " << m.total_reward << " av_speed " << m.av_speed_sum << " " << m.av_speed_samples << " actions "
    << m.actions_requested[0] << " " << m.actions_requested[1] << " " << m.actions_requested[2] << " blocked "
    << m.commands_blocked;
  return s.str();
}

/// One episode of `policy` ("rule", "always_right", "random", "d3qn") with SUMO seed `seed`:
/// two lines, the step digest (with the digest every 500 steps, to locate a change) and the metrics.
std::vector<std::string> record(const std::string& policy, std::uint64_t seed) {
  const ControlMode mode = policy == "rule" ? ControlMode::rule_based
                           : policy == "d3qn" ? ControlMode::rl_safe
                                              : ControlMode::rl;
  Env env(grl_test::sumo_config("recorded-" + policy, mode));
  grl::AgentParameters p;
  p.seed = 1;
  grl::D3QN agent(p);
  std::mt19937 rng(7);
  Env::actions_type actions = Env::actions_type::Ones();
  Digest d;
  std::ostringstream marks;
  env.reset(seed);
  for (int step = 1;; ++step) {
    if (policy == "always_right") actions.setConstant(2);
    if (policy == "random")
      for (int i = 0; i < Env::num_nodes; ++i) actions(i) = static_cast<std::int32_t>(rng() % 3);
    if (policy == "d3qn") actions = agent.act(env.observation(), false);
    const grl::StepResult r = env.step(actions);
    add_step(d, env, r);
    if (step % 500 == 0) marks << " " << grl::io::hex16(d.h);
    if (r.done || r.truncated) break;
  }
  return {policy + " seed " + std::to_string(seed) + " digest " + grl::io::hex16(d.h) + " marks" + marks.str(),
          policy + " metrics " + metrics_line(env.metrics())};
}

}  // namespace

TEST_CASE("ramp episodes: observations, rewards, commands and metrics equal the recording") {
  std::vector<std::string> lines;
  for (const char* policy : {"rule", "always_right", "random", "d3qn"}) {
    for (const std::uint64_t seed : {3u, 11u}) {
      for (auto& l : record(policy, seed)) lines.push_back(std::move(l));
    }
  }
  if (const char* out = std::getenv("GRL_RECORD_RAMP_EPISODES")) {
    std::ofstream f(out);
    f << "# ramp episodes: policy, SUMO seed, FNV-1a digest of every step (tests/sumo/test_ramp_recorded.cpp)\n";
    for (const auto& l : lines) f << l << "\n";
    FAIL("recording written to " << out << "; nothing compared");
  }
  std::ifstream in(GRL_TEST_DATA_DIR "/ramp_episodes.txt");
  REQUIRE_MESSAGE(in.good(), "cannot open " GRL_TEST_DATA_DIR "/ramp_episodes.txt");
  std::vector<std::string> expected;
  for (std::string l; std::getline(in, l);)
    if (!l.empty() && l[0] != '#') expected.push_back(l);
  REQUIRE(expected.size() == lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) CHECK(lines[i] == expected[i]);
}
