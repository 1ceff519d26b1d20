// libFuzzer harness for the checkpoint reader and the agent's section parsing
// (include/grl/io/checkpoint.hpp, binary.hpp, grl::read_checkpoint, grl::read_replay).
//
// Each input is a checkpoint file. It is loaded twice: as it is (exercises magic, version,
// length and checksum checks), and with the header's payload length and FNV-1a checksum
// recomputed (so mutations reach the signature, section index, agent metadata, weights and
// replay instead of stopping at the checksum). Properties:
//   - the only exception a load may throw is grl::io::CheckpointError;
//   - no single allocation during a load exceeds the input's size plus a fixed margin for
//     the agent's own buffers (a lying length must never size an allocation);
//   - after a successful load the agent acts and, with replay, updates without throwing.
// Anything else aborts, which libFuzzer reports as a finding.

#include "alloc_watch.hpp"
#include "fuzz_agent.hpp"

#include <grl/io/checkpoint.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <vector>

namespace {

using grl_test::TinyAgent;

// The agent's own buffers during a load (weights, Adam state, one replay chunk of 16 entries)
// are a few KB; 64 KiB leaves room for std::string growth in error messages.
constexpr std::size_t allocation_margin = 64 * 1024;

[[noreturn]] void finding(const char* what, const char* detail = "") {
  std::fprintf(stderr, "fuzz_checkpoint: %s %s\n", what, detail);
  std::abort();
}

void load_and_use(std::vector<std::byte> bytes) {
  const std::size_t size = bytes.size();
  // A fresh agent each time: a failed load may leave an emptied replay, by contract.
  TinyAgent agent(grl_test::tiny_parameters());
  bool loaded = false;
  {
    grl_test::AllocWatch watch;
    try {
      grl::io::CheckpointReader reader(std::move(bytes), "checkpoint 'fuzz'");
      grl::read_checkpoint(reader, agent);
      loaded = true;
    } catch (const grl::io::CheckpointError&) {
      // the documented outcome for a bad file
    } catch (const std::exception& e) {
      finding("load threw something other than CheckpointError:", e.what());
    }
    if (watch.largest() > size + allocation_margin) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "%zu bytes for a %zu-byte input", watch.largest(), size);
      finding("allocation larger than the input justifies:", buf);
    }
  }
  if (!loaded) return;
  try {
    (void)agent.act(grl_test::tiny_observation(1), false);
    (void)agent.act(grl_test::tiny_observation(2), true);
    if (agent.replay().size() >= 1) (void)agent.update();
  } catch (const std::exception& e) {
    finding("a loaded checkpoint made the agent throw:", e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::byte> raw(size);
  if (size) std::memcpy(raw.data(), data, size);
  if (size >= grl::io::checkpoint_header_size) {
    std::vector<std::byte> fixed = raw;
    const std::uint64_t length = size - grl::io::checkpoint_header_size;
    const std::uint64_t checksum =
        grl::io::fnv1a64(std::span<const std::byte>(fixed).subspan(grl::io::checkpoint_header_size));
    std::memcpy(fixed.data() + 16, &length, 8);
    std::memcpy(fixed.data() + 24, &checksum, 8);
    load_and_use(std::move(fixed));
  }
  load_and_use(std::move(raw));
  return 0;
}
