#pragma once
// Experience replay for graph observations, compact enough for 10^6 transitions of the ramp
// scenario: each state is stored once (a transition's s' is the next stored entry of the
// same episode), adjacency and mask are bit-packed, features are float, actions one byte.
// For 40 nodes × 8 features an entry is 1704 bytes (features 1280, adjacency 200, mask 8,
// reward 8, per-slot rewards 160, actions 40, flags), i.e. ≤ 2 KB per transition.
//
// Storage grows in chunks as entries arrive (nothing of the capacity is allocated up front);
// a push that opens a new chunk allocates, every other push does not, and once the ring is
// full nothing allocates again. Sampling is uniform over the stored transitions (or at
// positions a prioritized sampler chose, replay/prioritized.hpp) and writes into a
// caller-owned, preallocated ReplaySample, with n-step returns formed at sample time
// (replay/n_step.hpp).

#include <grl/graph/observation.hpp>
#include <grl/core/rng.hpp>
#include <grl/replay/bit_packing.hpp>
#include <grl/replay/n_step.hpp>
#include <grl/replay/replay_sample.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace grl {

template <int N, int F, class Scalar = float>
class ReplayBuffer {
 public:
  using observation_type = GraphObservation<N, F, Scalar>;
  using actions_type = ActionVector<N>;
  using agent_rewards_type = Eigen::Array<Scalar, N, 1>;
  using sample_type = ReplaySample<N, F, Scalar>;

  static constexpr int adjacency_words = (N * N + 63) / 64;
  static constexpr int mask_words = (N + 63) / 64;

  /// One stored state and, when has_next, the transition that leaves it.
  struct Entry {
    std::array<float, static_cast<std::size_t>(N) * F> features;
    std::array<std::uint64_t, adjacency_words> adjacency;  ///< bit k = adjacency.data()[k]
    std::array<std::uint64_t, mask_words> mask;
    double reward;
    std::array<float, N> agent_rewards;  ///< read only when flags has flag_agent_rewards
    std::array<std::uint8_t, N> actions;
    std::uint8_t flags;
  };
  static constexpr std::size_t bytes_per_transition = sizeof(Entry);
  static constexpr std::int64_t max_capacity =
      static_cast<std::int64_t>((std::int64_t{1} << 40) / sizeof(Entry));

  /// `capacity`: stored states (each but an episode's last carries one transition), ≥ 2.
  /// `chunk_entries`: growth step of the storage.
  explicit ReplayBuffer(std::int64_t capacity, std::int64_t chunk_entries = 1024)
      : capacity_(capacity), chunk_(chunk_entries) {
    if (capacity < 2) {
      throw std::invalid_argument("ReplayBuffer: capacity " + std::to_string(capacity) +
                                  ", expected ≥ 2 (a transition needs two states)");
    }
    // A bound that keeps sizes far from overflow (1 TiB of entries); whether a capacity fits
    // this machine's memory is the caller's check (storage only grows as entries arrive).
    if (capacity > max_capacity) {
      throw std::invalid_argument("ReplayBuffer: capacity " + std::to_string(capacity) +
                                  ", expected at most " + std::to_string(max_capacity) +
                                  " (1 TiB of " + std::to_string(sizeof(Entry)) + "-byte entries)");
    }
    if (chunk_entries < 1) {
      throw std::invalid_argument("ReplayBuffer: chunk_entries " +
                                  std::to_string(chunk_entries) + ", expected ≥ 1");
    }
    if (chunk_ > capacity_) chunk_ = capacity_;
    chunks_.reserve(static_cast<std::size_t>((capacity_ + chunk_ - 1) / chunk_));
  }

  /// Stores (s, a, r, s'). When s is the s' of the previous push and that push neither ended
  /// nor truncated the episode, s is not stored again. `done`: s' is terminal (no bootstrap);
  /// `truncated`: the episode stops at s' but s' still bootstraps. Actions of slots with
  /// mask 0 are not stored; others must lie in [0, 255].
  void push(const observation_type& s, const actions_type& a, double reward,
            const observation_type& s_next, bool done, bool truncated) {
    push_impl(s, a, reward, nullptr, s_next, done, truncated);
  }

  /// As push() with a reward per slot (stored as float; read for slots with mask 1 in s).
  /// `reward` is the shared reward the transition also keeps (e.g. their sum).
  template <class Rewards>
  void push(const observation_type& s, const actions_type& a, double reward, const Rewards& agent_rewards,
            const observation_type& s_next, bool done, bool truncated) {
    static_assert(Rewards::SizeAtCompileTime == N, "ReplayBuffer::push: one reward per slot");
    std::array<float, N> r;
    for (int n = 0; n < N; ++n) r[static_cast<std::size_t>(n)] = static_cast<float>(agent_rewards(n));
    push_impl(s, a, reward, &r, s_next, done, truncated);
  }

 private:
  void push_impl(const observation_type& s, const actions_type& a, double reward,
                 const std::array<float, N>* agent_rewards, const observation_type& s_next, bool done,
                 bool truncated) {
    if (!(open_ && stored_ > 0 && matches(entry(newest()), s))) write_state(s);
    Entry& e = entry(newest());
    for (int n = 0; n < N; ++n) {
      if (s.mask(n) != 0 && (a(n) < 0 || a(n) > 255)) {
        throw std::invalid_argument("ReplayBuffer::push: action " + std::to_string(a(n)) +
                                    " of slot " + std::to_string(n) + ", expected 0..255");
      }
      e.actions[n] = s.mask(n) != 0 ? static_cast<std::uint8_t>(a(n)) : 0;
    }
    e.reward = reward;
    if (agent_rewards) e.agent_rewards = *agent_rewards;
    e.flags = static_cast<std::uint8_t>(flag_has_next | (done ? flag_done : 0) |
                                        (agent_rewards ? flag_agent_rewards : 0));
    ++transitions_;
    // Written after e is complete: if it overwrites the oldest entry, that is never e.
    write_state(s_next);
    open_ = !(done || truncated);
  }

 public:

  /// Transitions available for sampling.
  std::int64_t size() const { return transitions_; }
  std::int64_t capacity() const { return capacity_; }
  std::int64_t stored_states() const { return stored_; }
  bool empty() const { return transitions_ == 0; }
  /// Bytes of entry storage allocated so far (grows by chunks up to capacity).
  std::size_t allocated_bytes() const {
    std::size_t total = 0;
    for (std::size_t c = 0; c < chunks_.size(); ++c) total += chunk_size(c) * sizeof(Entry);
    return total;
  }

  /// Fills out.size() transitions drawn uniformly (with replacement) from the buffer, with
  /// returns over up to `steps.n` steps (the one-step transitions by default).
  void sample(Rng& rng, sample_type& out, const NStep& steps = {}) const {
    if (transitions_ == 0) throw std::logic_error("ReplayBuffer::sample: the buffer is empty");
    for (int i = 0; i < out.size(); ++i) load_sample(draw(rng), out, i, steps);
  }

  /// A ring position drawn uniformly among those carrying a transition (the buffer must not
  /// be empty). Rejection over stored states: at most one state per episode is rejected, so
  /// the expected number of draws is < 2.
  std::int64_t draw(Rng& rng) const {
    std::int64_t p;
    do {
      p = static_cast<std::int64_t>(rng.below(static_cast<std::uint64_t>(stored_)));
    } while ((entry(p).flags & flag_has_next) == 0);
    return p;
  }

  /// Writes the transition at ring position p into row i of `out`, with its return over up to
  /// `steps.n` steps (replay/n_step.hpp; n = 1 is the stored transition as it is). Also
  /// sets out.indices[i] = p; out.weights is the sampler's and left as it is.
  void load_sample(std::int64_t p, sample_type& out, int i, const NStep& steps = {}) const {
    if (!has_transition(p)) {
      throw std::out_of_range("ReplayBuffer::load_sample: position " + std::to_string(p) + " holds no transition");
    }
    if (steps.n < 1 || steps.n > 255) {
      throw std::invalid_argument("ReplayBuffer::load_sample: n = " + std::to_string(steps.n) + ", expected 1..255");
    }
    const auto row = static_cast<std::size_t>(i);
    const Entry& first = entry(p);
    unpack(first, out.states[row]);
    for (int n = 0; n < N; ++n) out.actions[row](n) = first.actions[static_cast<std::size_t>(n)];
    // Returns in double, rounded once to Scalar: for n = 1 they are the stored rewards.
    const auto g = detail::n_step_return<N>(Ring{*this}, p, steps);
    unpack(entry(g.bootstrap), out.next_states[row]);
    out.rewards[row] = static_cast<Scalar>(g.shared);
    for (int n = 0; n < N; ++n) out.agent_rewards[row](n) = static_cast<Scalar>(g.slots[static_cast<std::size_t>(n)]);
    out.bootstrap_steps[row] = g.bootstrap_steps;
    out.done[row] = g.done ? 1 : 0;
    out.indices[row] = p;
  }

  /// Where the last push put its transition: the state before the newest (which is its s'
  /// and carries none). Meaningful after a push.
  std::int64_t last_pushed_position() const { return (write_ + 2 * capacity_ - 2) % capacity_; }
  /// The newest stored state.
  std::int64_t newest_position() const { return newest(); }

  /// The per-slot rewards of the transition at p (each slot the shared reward when it was
  /// pushed with one for all).
  void load_agent_rewards(std::int64_t p, agent_rewards_type& out) const {
    const Entry& e = entry(p);
    if ((e.flags & flag_agent_rewards) == 0) {
      out.setConstant(static_cast<Scalar>(e.reward));
      return;
    }
    for (int n = 0; n < N; ++n) out(n) = static_cast<Scalar>(e.agent_rewards[static_cast<std::size_t>(n)]);
  }

  /// The transition stored at ring position p (p must carry one): for tests and tools.
  void load(std::int64_t p, observation_type& s, observation_type& s_next, actions_type& a,
            Scalar& reward, std::uint8_t& done) const {
    const Entry& e = entry(p);
    if ((e.flags & flag_has_next) == 0) {
      throw std::out_of_range("ReplayBuffer::load: position " + std::to_string(p) +
                              " holds no transition");
    }
    unpack(e, s);
    unpack(entry((p + 1) % capacity_), s_next);
    for (int n = 0; n < N; ++n) a(n) = e.actions[n];
    reward = static_cast<Scalar>(e.reward);
    done = (e.flags & flag_done) != 0 ? 1 : 0;
  }
  bool has_transition(std::int64_t p) const {
    return p >= 0 && p < stored_ && (entry(p).flags & flag_has_next) != 0;
  }

  void clear() {
    stored_ = transitions_ = write_ = 0;
    open_ = false;
  }

  /// The ring's bookkeeping; with the entries it is the buffer's whole state.
  struct Counters {
    std::int64_t stored = 0;       ///< entries holding a state (≤ capacity)
    std::int64_t transitions = 0;  ///< entries carrying a transition
    std::int64_t write = 0;        ///< ring position of the next state
    bool open = false;             ///< the newest state may be continued by the next push
  };
  Counters counters() const { return {stored_, transitions_, write_, open_}; }

  /// Calls f(bytes) for the stored entries in ring order, one contiguous run per chunk
  /// (for persistence: the bytes are Entry objects as stored).
  template <class Visit>
  void for_each_stored_run(Visit&& f) const {
    for (std::int64_t begin = 0; begin < stored_; begin += chunk_) {
      const auto n = static_cast<std::size_t>(std::min(chunk_, stored_ - begin));
      f(std::as_bytes(std::span<const Entry>(&entry(begin), n)));
    }
  }

  /// Replaces the contents by `c` and the stored entries `bytes` (stored × sizeof(Entry),
  /// as for_each_stored_run gave them). Checks that counters and entries agree and that every
  /// stored action of a present slot is below `action_limit` (the agent passes its action
  /// count: a stored action indexes a Q row at every later update). Throws
  /// std::invalid_argument naming the inconsistency; the buffer is then empty.
  void restore(const Counters& c, std::span<const std::byte> bytes, int action_limit = 256) {
    if (c.stored < 0 || c.stored > capacity_ || c.transitions < 0 ||
        c.transitions > std::max<std::int64_t>(c.stored - 1, 0) || c.write < 0 || c.write >= capacity_ ||
        (c.stored < capacity_ && c.write != c.stored)) {
      clear();
      throw std::invalid_argument("inconsistent replay counters (stored " + std::to_string(c.stored) +
                                  ", transitions " + std::to_string(c.transitions) + ", write position " +
                                  std::to_string(c.write) + ", capacity " + std::to_string(capacity_) + ")");
    }
    if (bytes.size() != static_cast<std::size_t>(c.stored) * sizeof(Entry)) {
      clear();
      throw std::invalid_argument("replay entries of " + std::to_string(bytes.size()) + " bytes, expected " +
                                  std::to_string(c.stored) + " × " + std::to_string(sizeof(Entry)));
    }
    clear();
    for (std::int64_t begin = 0; begin < c.stored; begin += chunk_) {
      ensure_allocated(begin);
      const auto n = static_cast<std::size_t>(std::min(chunk_, c.stored - begin));
      std::memcpy(&entry(begin), bytes.data() + static_cast<std::size_t>(begin) * sizeof(Entry), n * sizeof(Entry));
    }
    stored_ = c.stored;
    transitions_ = c.transitions;
    write_ = c.write;
    open_ = c.open;
    // A transition's successor must be a stored state: the newest entry carries none.
    std::int64_t counted = 0;
    for (std::int64_t p = 0; p < stored_; ++p) counted += (entry(p).flags & flag_has_next) != 0;
    if (counted != transitions_ || (stored_ > 0 && (entry(newest()).flags & flag_has_next) != 0)) {
      clear();
      throw std::invalid_argument("replay entries disagree with the counters (" + std::to_string(counted) +
                                  " transitions flagged, " + std::to_string(c.transitions) + " recorded)");
    }
    for (std::int64_t p = 0; p < stored_; ++p) {
      const Entry& e = entry(p);
      if ((e.flags & flag_has_next) == 0) continue;
      for (int n = 0; n < N; ++n) {
        if (mask_bit(e, n) && e.actions[static_cast<std::size_t>(n)] >= action_limit) {
          const int action = e.actions[static_cast<std::size_t>(n)];
          clear();
          throw std::invalid_argument("replay entry " + std::to_string(p) + " holds action " +
                                      std::to_string(action) + " for slot " + std::to_string(n) + ", expected 0.." +
                                      std::to_string(action_limit - 1));
        }
      }
    }
  }

 private:
  static constexpr std::uint8_t flag_has_next = 1;
  static constexpr std::uint8_t flag_done = 2;
  static constexpr std::uint8_t flag_agent_rewards = 4;

  static bool mask_bit(const Entry& e, int n) { return bits::test(e.mask, n); }
  /// Slot n's reward of the transition leaving e (the shared one unless stored per slot).
  static double reward_of(const Entry& e, int n) {
    return (e.flags & flag_agent_rewards) != 0 ? static_cast<double>(e.agent_rewards[static_cast<std::size_t>(n)])
                                               : e.reward;
  }
  /// What the n-step walk reads of the ring (detail::n_step_return).
  struct Ring {
    const ReplayBuffer& buffer;
    const Entry& at(std::int64_t p) const { return buffer.entry(p); }
    std::int64_t after(std::int64_t p) const { return (p + 1) % buffer.capacity_; }
    static bool done(const Entry& e) { return (e.flags & flag_done) != 0; }
    static bool has_next(const Entry& e) { return (e.flags & flag_has_next) != 0; }
    static bool present(const Entry& e, int n) { return mask_bit(e, n); }
    static double reward(const Entry& e) { return e.reward; }
    static double reward(const Entry& e, int n) { return reward_of(e, n); }
  };

  std::int64_t newest() const { return (write_ + capacity_ - 1) % capacity_; }

  std::size_t chunk_size(std::size_t c) const {
    const std::int64_t begin = static_cast<std::int64_t>(c) * chunk_;
    return static_cast<std::size_t>(std::min(chunk_, capacity_ - begin));
  }
  void ensure_allocated(std::int64_t p) {
    const auto c = static_cast<std::size_t>(p / chunk_);
    while (chunks_.size() <= c) {
      chunks_.push_back(std::make_unique_for_overwrite<Entry[]>(chunk_size(chunks_.size())));
    }
  }
  Entry& entry(std::int64_t p) {
    return chunks_[static_cast<std::size_t>(p / chunk_)][static_cast<std::size_t>(p % chunk_)];
  }
  const Entry& entry(std::int64_t p) const {
    return chunks_[static_cast<std::size_t>(p / chunk_)][static_cast<std::size_t>(p % chunk_)];
  }

  void write_state(const observation_type& s) {
    ensure_allocated(write_);
    Entry& e = entry(write_);
    if (write_ < stored_ && (e.flags & flag_has_next) != 0) --transitions_;  // overwritten
    pack(s, e);
    e.flags = 0;
    write_ = (write_ + 1) % capacity_;
    if (stored_ < capacity_) ++stored_;
  }

  static void pack(const observation_type& s, Entry& e) {
    for (int r = 0; r < N; ++r) {
      for (int c = 0; c < F; ++c) e.features[r * F + c] = static_cast<float>(s.features(r, c));
    }
    bits::pack<N * N>(s.adjacency.data(), e.adjacency);
    bits::pack<N>(s.mask.data(), e.mask);
    std::memset(e.actions.data(), 0, e.actions.size());
    e.agent_rewards.fill(0.0f);
    e.reward = 0.0;
  }

  static void unpack(const Entry& e, observation_type& s) {
    for (int r = 0; r < N; ++r) {
      for (int c = 0; c < F; ++c) s.features(r, c) = static_cast<Scalar>(e.features[r * F + c]);
    }
    bits::unpack<N * N>(e.adjacency, s.adjacency.data());
    bits::unpack<N>(e.mask, s.mask.data());
  }

  /// Is s the state stored in e (as packing would store it)?
  bool matches(const Entry& e, const observation_type& s) {
    for (int r = 0; r < N; ++r) {
      for (int c = 0; c < F; ++c) {
        if (e.features[r * F + c] != static_cast<float>(s.features(r, c))) return false;
      }
    }
    bits::pack<N>(s.mask.data(), scratch_mask_);
    if (scratch_mask_ != e.mask) return false;
    bits::pack<N * N>(s.adjacency.data(), scratch_adjacency_);
    return scratch_adjacency_ == e.adjacency;
  }

  std::int64_t capacity_;
  std::int64_t chunk_;
  std::vector<std::unique_ptr<Entry[]>> chunks_;
  std::int64_t stored_ = 0;       ///< entries holding a state (≤ capacity)
  std::int64_t transitions_ = 0;  ///< entries with has_next
  std::int64_t write_ = 0;        ///< ring position of the next state
  bool open_ = false;             ///< the newest state may be continued by the next push
  std::array<std::uint64_t, adjacency_words> scratch_adjacency_{};
  std::array<std::uint64_t, mask_words> scratch_mask_{};
};

}  // namespace grl
