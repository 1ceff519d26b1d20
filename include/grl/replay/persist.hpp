#pragma once
// A ReplayBuffer as checkpoint bytes and back. Layout (little-endian): capacity, entry size,
// stored states, transitions, write position (i64 each), open flag (u8), then the stored
// entries as they sit in memory: readable by the same build with the same shapes, which the
// entry size and the checkpoint's shape signature guard.
//
// A PrioritizedSampler's priorities go beside it (the agent's section "priorities"): stored
// states (i64, the replay's), the largest priority so far (f64), then per stored state its
// sum-tree leaf p^α (f64; 0 exactly where no transition leaves the state). The inner sums are
// rebuilt from the leaves, which gives the tree bit for bit (replay/sum_tree.hpp).

#include <grl/io/binary.hpp>
#include <grl/replay/prioritized.hpp>
#include <grl/replay/replay_buffer.hpp>
#include <grl/core/fields.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace grl {

template <int N, int F, class Scalar>
void write_replay(io::ByteWriter& w, const ReplayBuffer<N, F, Scalar>& buffer) {
  using Buffer = ReplayBuffer<N, F, Scalar>;
  const auto c = buffer.counters();
  w.put<std::int64_t>(buffer.capacity());
  w.put<std::int64_t>(static_cast<std::int64_t>(Buffer::bytes_per_transition));
  w.put<std::int64_t>(c.stored);
  w.put<std::int64_t>(c.transitions);
  w.put<std::int64_t>(c.write);
  w.put<std::uint8_t>(c.open ? 1 : 0);
  w.reserve(w.size() + static_cast<std::size_t>(c.stored) * Buffer::bytes_per_transition);
  buffer.for_each_stored_run([&](std::span<const std::byte> run) { w.append(run.data(), run.size()); });
}

/// Reads what write_replay wrote into a buffer of the same capacity; `action_limit` as for
/// ReplayBuffer::restore. Throws io::CheckpointError naming the bad field; a damaged
/// section leaves the buffer empty.
template <int N, int F, class Scalar>
void read_replay(io::ByteReader& r, ReplayBuffer<N, F, Scalar>& buffer, int action_limit = 256) {
  using Buffer = ReplayBuffer<N, F, Scalar>;
  const auto capacity = r.get<std::int64_t>("replay capacity");
  if (capacity != buffer.capacity()) {
    throw io::CheckpointError(r.what() + ": replay capacity " + std::to_string(capacity) + ", this buffer has " +
                              std::to_string(buffer.capacity()));
  }
  const auto entry_size = r.get<std::int64_t>("replay entry size");
  if (entry_size != static_cast<std::int64_t>(Buffer::bytes_per_transition)) {
    throw io::CheckpointError(r.what() + ": replay entry size " + std::to_string(entry_size) + ", expected " +
                              std::to_string(Buffer::bytes_per_transition));
  }
  typename Buffer::Counters c;
  c.stored = r.get<std::int64_t>("replay stored states");
  c.transitions = r.get<std::int64_t>("replay transitions");
  c.write = r.get<std::int64_t>("replay write position");
  const auto open = r.get<std::uint8_t>("replay open flag");
  if (open > 1 || c.stored < 0 || c.stored > capacity) {
    throw io::CheckpointError(r.what() + ": inconsistent replay counters (stored " + std::to_string(c.stored) +
                              ", open flag " + std::to_string(open) + ")");
  }
  c.open = open != 0;
  // Checked against the bytes present before anything is allocated.
  const auto bytes = r.take(static_cast<std::size_t>(c.stored) * Buffer::bytes_per_transition, "replay entries");
  try {
    buffer.restore(c, bytes, action_limit);
  } catch (const std::invalid_argument& e) {
    throw io::CheckpointError(r.what() + ": " + e.what());
  }
}

template <int N, int F, class Scalar>
void write_priorities(io::ByteWriter& w, const PrioritizedSampler<N, F, Scalar>& sampler,
                      const ReplayBuffer<N, F, Scalar>& buffer) {
  const std::int64_t stored = buffer.stored_states();
  w.put<std::int64_t>(stored);
  w.put<double>(sampler.max_priority());
  w.reserve(w.size() + static_cast<std::size_t>(stored) * sizeof(double));
  for (std::int64_t p = 0; p < stored; ++p) w.put<double>(sampler.tree().get(p));
}

/// Reads what write_priorities wrote, for `buffer` as already restored from the same
/// checkpoint. Throws io::CheckpointError naming the bad field or position; the sampler is
/// then unchanged.
template <int N, int F, class Scalar>
void read_priorities(io::ByteReader& r, PrioritizedSampler<N, F, Scalar>& sampler,
                     const ReplayBuffer<N, F, Scalar>& buffer) {
  const auto stored = r.get<std::int64_t>("priority count");
  if (stored != buffer.stored_states()) {
    throw io::CheckpointError(r.what() + ": priorities for " + std::to_string(stored) + " stored states, the replay holds " +
                              std::to_string(buffer.stored_states()));
  }
  const auto largest = r.get<double>("largest priority");
  if (!std::isfinite(largest) || !(largest > 0.0)) {
    throw io::CheckpointError(r.what() + ": largest priority " + fields::format_number(largest) +
                              ", expected a finite number > 0");
  }
  const auto bytes = r.take(static_cast<std::size_t>(stored) * sizeof(double), "priorities");
  std::vector<double> leaves(static_cast<std::size_t>(stored));
  if (!leaves.empty()) std::memcpy(leaves.data(), bytes.data(), bytes.size());
  for (std::int64_t p = 0; p < stored; ++p) {
    const double q = leaves[static_cast<std::size_t>(p)];
    const bool transition = buffer.has_transition(p);
    if (!std::isfinite(q) || q < 0.0 || (q > 0.0) != transition) {
      throw io::CheckpointError(r.what() + ": priority " + fields::format_number(q) + " at replay position " + std::to_string(p) +
                                ", expected " + (transition ? "a finite number > 0 (it holds a transition)"
                                                            : "0 (it holds no transition)"));
    }
  }
  if (r.remaining() != 0) {
    throw io::CheckpointError(r.what() + ": " + std::to_string(r.remaining()) + " bytes after the priorities");
  }
  sampler.restore(largest, leaves);
}

}  // namespace grl
