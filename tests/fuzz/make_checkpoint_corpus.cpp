// Writes the checkpoint fuzzer's seed corpus: valid checkpoints of the tiny agent
// (fuzz_agent.hpp) without replay, with a replay mid-episode and with a wrapped replay.
// Usage: make_checkpoint_corpus <directory>. The files are committed in
// tests/fuzz/corpus/checkpoint/; rerun this when the format or the tiny agent changes.

#include "fuzz_agent.hpp"

#include <cstdio>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <directory>\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  using grl_test::TinyAgent;
  TinyAgent agent(grl_test::tiny_parameters());
  grl::save_checkpoint(agent, dir / "fresh_no_replay.ckpt");
  // Episodes of 5 steps: the last one ends with done, so the replay holds closed episodes.
  auto run_steps = [&agent](int first, int count) {
    for (int t = first; t < first + count; ++t) {
      const auto s = grl_test::tiny_observation(t);
      const auto a = agent.act(s);
      const bool done = t % 5 == 4;
      agent.observe(s, a, 0.25 * t, grl_test::tiny_observation(t + 1), grl::StepResult{0.25 * t, done, false});
    }
  };
  run_steps(0, 7);  // mid-episode: the replay's newest state is open
  grl::save_checkpoint(agent, dir / "mid_episode_replay.ckpt", true);
  grl::save_checkpoint(agent, dir / "mid_episode_no_replay.ckpt", false);
  run_steps(7, 18);  // past the capacity of 16: the ring has wrapped
  grl::save_checkpoint(agent, dir / "wrapped_replay.ckpt", true);
  std::printf("wrote 4 checkpoints to %s\n", dir.c_str());
  return 0;
}
