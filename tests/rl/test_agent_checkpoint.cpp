// The agent's checkpoints: a round trip (identical Q, weights and continued training), loading
// into another network or target rule, and damaged files.

#include "agent_test_util.hpp"
#include "scratch_dir.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

using namespace grl_test;
namespace fs = std::filesystem;

namespace {

/// In this process's scratch directory: test cases running at once never share a file.
fs::path temp_file(const std::string& name) { return grl_test::scratch_path(name); }

/// Hyper-parameters are not part of a checkpoint (they are the run's configuration), so a
/// loader is built with the same ones; only the seed differs.
grl::AgentParameters short_warmup(std::uint64_t seed) {
  grl::AgentParameters p = fast_parameters(seed);
  p.random_steps = 40;
  p.replay_start_size = 40;
  return p;
}

template <class Agent>
Agent trained(std::uint64_t seed, int steps) {
  Agent agent(short_warmup(seed));
  Env env;
  std::uint64_t e = 100;
  while (agent.steps() < steps) run_episode(agent, env, e++, true);
  return agent;
}

}  // namespace

TEST_CASE_TEMPLATE("save and load: identical Q, weights and continued training", Agent, SmallDQN,
                   SmallD3QN) {
  Agent agent = trained<Agent>(11, 150);
  const auto path = temp_file("grl_test_agent_roundtrip.ckpt");
  grl::save_checkpoint(agent, path, true);
  Agent restored(short_warmup(99));  // other seed: everything must come from the file
  grl::load_checkpoint(restored, path);
  Env env;
  const auto s = env.reset(4242);
  const auto q1 = agent.q_values(s).topRows(N).eval();
  const auto q2 = restored.q_values(s).topRows(N).eval();
  CHECK(q1 == q2);
  CHECK(std::equal(agent.target_network().parameters().begin(), agent.target_network().parameters().end(),
                   restored.target_network().parameters().begin()));
  CHECK(restored.steps() == agent.steps());
  CHECK(restored.updates() == agent.updates());
  CHECK(restored.replay().size() == agent.replay().size());
  // With replay, RNG and Adam state restored, training continues bit-identically.
  for (int e = 0; e < 5; ++e) {
    Env e1, e2;
    CHECK(run_episode(agent, e1, 500 + e, true) == run_episode(restored, e2, 500 + e, true));
  }
  CHECK(agent.take_episode_stats().mean_loss == restored.take_episode_stats().mean_loss);
  CHECK(std::equal(agent.network().parameters().begin(), agent.network().parameters().end(),
                   restored.network().parameters().begin()));
  // Without replay the file is much smaller and the replay of the loader stays as it was.
  grl::save_checkpoint(agent, path, false);
  Agent fresh(fast_parameters(1));
  grl::load_checkpoint(fresh, path);
  CHECK(fresh.replay().size() == 0);
  CHECK(fresh.q_values(s).topRows(N).eval() == agent.q_values(s).topRows(N).eval());
  fs::remove(path);
}

TEST_CASE("loading into another network or agent fails and names what differs") {
  SmallDQN agent(fast_parameters(1));
  const auto path = temp_file("grl_test_agent_mismatch.ckpt");
  grl::save_checkpoint(agent, path);
  SUBCASE("another head") {
    SmallDuelingDQN other(fast_parameters(1));
    // The error names the layer whose shape differs, as the network's walk names it.
    CHECK_THROWS_WITH_AS(grl::load_checkpoint(other, path),
                         doctest::Contains("'DuelingHead 32x(1+3)' in this network (layer head)"),
                         grl::io::CheckpointError);
  }
  SUBCASE("another number of slots") {
    grl::DQNAgent<10, 8, 3> other(fast_parameters(1));
    CHECK_THROWS_WITH_AS(grl::load_checkpoint(other, path), doctest::Contains("'N=8' in the file, 'N=10' in this network"),
                         grl::io::CheckpointError);
  }
  SUBCASE("another target rule, same network") {
    SmallDoubleDQN other(fast_parameters(1));
    CHECK_THROWS_WITH_AS(grl::load_checkpoint(other, path), doctest::Contains("plain target rule, this agent uses double"),
                         grl::io::CheckpointError);
  }
  SUBCASE("the failed load leaves the agent unchanged") {
    SmallDoubleDQN other(fast_parameters(1));
    const std::vector<float> before(other.network().parameters().begin(), other.network().parameters().end());
    CHECK_THROWS(grl::load_checkpoint(other, path));
    CHECK(std::equal(before.begin(), before.end(), other.network().parameters().begin()));
  }
  fs::remove(path);
}

TEST_CASE("damaged checkpoint files fail with a clear error") {
  const auto path = temp_file("grl_test_agent_corrupt.ckpt");
  // Built once: doctest re-runs the body for every subcase.
  static const std::vector<char> bytes = [&] {
    grl::save_checkpoint(trained<SmallD3QN>(3, 120), path, true);
    std::vector<char> b(fs::file_size(path));
    std::ifstream(path, std::ios::binary).read(b.data(), static_cast<std::streamsize>(b.size()));
    return b;
  }();
  auto write = [&](const std::vector<char>& b) {
    std::ofstream(path, std::ios::binary | std::ios::trunc).write(b.data(), static_cast<std::streamsize>(b.size()));
  };
  SmallD3QN other(fast_parameters(1));
  SUBCASE("truncated") {
    write(std::vector<char>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 2)));
    CHECK_THROWS_WITH_AS(grl::load_checkpoint(other, path), doctest::Contains("truncated"), grl::io::CheckpointError);
  }
  SUBCASE("a flipped byte in the weights") {
    auto b = bytes;
    b[b.size() / 3] ^= 0x40;
    write(b);
    CHECK_THROWS_WITH_AS(grl::load_checkpoint(other, path), doctest::Contains("checksum mismatch"), grl::io::CheckpointError);
  }
  SUBCASE("not a checkpoint") {
    write(std::vector<char>(100, 'x'));
    CHECK_THROWS_WITH_AS(grl::load_checkpoint(other, path), doctest::Contains("bad magic"), grl::io::CheckpointError);
  }
  SUBCASE("another replay capacity") {
    grl::AgentParameters p = fast_parameters(1);
    p.replay_capacity = 100;
    SmallD3QN small(p);
    write(bytes);
    CHECK_THROWS_WITH_AS(grl::load_checkpoint(small, path), doctest::Contains("replay capacity 5000"), grl::io::CheckpointError);
  }
  fs::remove(path);
}
