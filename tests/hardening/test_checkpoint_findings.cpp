// Regression tests for what the checkpoint fuzzer (tests/fuzz/fuzz_checkpoint.cpp) found.
// Finding 1: a replay entry whose stored action is >= the agent's action count loaded
// without complaint, and the next update() threw from TdBatch ("action 82 at row 1") in the
// middle of training. ReplayBuffer::read now rejects it at load time.

#include "fuzz_agent.hpp"

#include <grl/io/checkpoint.hpp>

#include <doctest/doctest.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

namespace {

using grl_test::TinyAgent;
using Entry = TinyAgent::replay_type::Entry;

/// A checkpoint of the tiny agent after 3 steps of one episode, with its replay.
std::vector<std::byte> checkpoint_with_replay() {
  TinyAgent agent(grl_test::tiny_parameters());
  for (int t = 0; t < 3; ++t) {
    const auto s = grl_test::tiny_observation(t);
    agent.observe(s, TinyAgent::actions_type::Ones(), 1.0, grl_test::tiny_observation(t + 1),
                  grl::StepResult{1.0, false, false});
  }
  grl::io::CheckpointWriter w(agent.shape_signature());
  grl::write_checkpoint(w, agent, true);
  return w.serialise();
}

/// Offset of the first replay entry: after the section's name "replay" and its length,
/// the replay's five counters (8 bytes each) and its open flag.
std::size_t first_entry_offset(const std::vector<std::byte>& file) {
  const char name[] = "\x06\0\0\0\0\0\0\0replay";
  for (std::size_t i = 0; i + sizeof name - 1 <= file.size(); ++i) {
    if (std::memcmp(file.data() + i, name, sizeof name - 1) == 0) return i + (sizeof name - 1) + 8 + 5 * 8 + 1;
  }
  FAIL("no replay section in the checkpoint");
  return 0;
}

void fix_header(std::vector<std::byte>& file) {
  const std::uint64_t checksum =
      grl::io::fnv1a64(std::span<const std::byte>(file).subspan(grl::io::checkpoint_header_size));
  std::memcpy(file.data() + 24, &checksum, 8);
}

std::string load_error(std::vector<std::byte> file) {
  TinyAgent agent(grl_test::tiny_parameters());
  try {
    grl::read_checkpoint(grl::io::CheckpointReader(std::move(file), "checkpoint 'test'"), agent);
  } catch (const grl::io::CheckpointError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("a replay action beyond the agent's actions is rejected at load, naming entry, slot and range") {
  const auto valid = checkpoint_with_replay();
  auto file = valid;
  REQUIRE(load_error(file).empty());
  // tiny_observation(0) has slots 1 and 2 present; entry 0 carries the first transition.
  const std::size_t slot1 = first_entry_offset(file) + offsetof(Entry, actions) + 1;
  REQUIRE(std::to_integer<int>(file[slot1]) == 1);

  file[slot1] = std::byte{2};  // the largest valid action still loads
  fix_header(file);
  CHECK(load_error(file).empty());

  file[slot1] = std::byte{3};
  fix_header(file);
  const std::string msg = load_error(file);
  CHECK(msg.find("replay entry 0 holds action 3 for slot 1, expected 0..2") != std::string::npos);

  // An agent whose replay failed to load keeps none of it (it would be sampled otherwise).
  TinyAgent agent(grl_test::tiny_parameters());
  grl::read_checkpoint(grl::io::CheckpointReader(valid, "checkpoint 'valid'"), agent);
  REQUIRE(agent.replay().size() == 3);
  CHECK_THROWS_AS(grl::read_checkpoint(grl::io::CheckpointReader(file, "checkpoint 'test'"), agent),
                  grl::io::CheckpointError);
  CHECK(agent.replay().size() == 0);
}

TEST_CASE("the slot of an absent vehicle may hold any byte: only present slots are checked") {
  auto file = checkpoint_with_replay();
  const std::size_t slot0 = first_entry_offset(file) + offsetof(Entry, actions);  // mask 0
  file[slot0] = std::byte{200};
  fix_header(file);
  CHECK(load_error(file).empty());
}
