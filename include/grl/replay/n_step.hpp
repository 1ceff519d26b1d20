#pragma once
// n-step returns, formed at sample time by walking forward through the stored entries of the
// transition's episode (docs/semantics.md): per slot i, G_i = Σ_{k<m} γ^k r_{t+k,i} and a
// bootstrap from s_{t+m} with γ^m, where m ≤ n stops early at `done` (no bootstrap), at the
// last stored state of the episode (truncation, or an episode still running: bootstrap from
// it), and for slot i alone when its AV leaves (mask_i(s_{t+k+1}) = 0: no bootstrap). The walk
// follows the has-next links: a state carries one only when the next stored entry is its
// successor in the same episode, and the newest entry never carries one, so a walk can cross
// neither an episode's end nor the ring's write position.

#include <array>
#include <cstddef>
#include <cstdint>

namespace grl {

/// How a sampled transition's return is formed: over up to `n` steps with discount `gamma`
/// (n = 1: the stored one-step transition; gamma is then not used).
struct NStep {
  int n = 1;
  double gamma = 1.0;
};

namespace detail {

/// The return of one transition over up to n steps, in double (the caller rounds it once).
template <int N>
struct NStepReturn {
  double shared = 0.0;                            ///< G of the shared reward
  std::array<double, N> slots{};                  ///< G_i per slot
  std::array<std::uint8_t, N> bootstrap_steps{};  ///< m per slot; 0: no bootstrap
  std::int64_t bootstrap = 0;                     ///< ring position of s_{t+m}
  bool done = false;                              ///< the walk ended at a terminal state
};

/// Walks from the transition at ring position p (which must carry one) over up to steps.n
/// ≤ 255 steps. `ring` is what the walk reads of the stored entries: ring.at(p) the entry at
/// p, ring.after(p) the position after p; per entry e, ring.done(e) (the transition leaving e
/// ends the episode), ring.has_next(e) (a transition leaves e), ring.present(e, i) (slot i is
/// in e's state), ring.reward(e) and ring.reward(e, i) (the shared and slot i's reward of the
/// transition leaving e). With n = 1 the return is the stored transition as it is.
template <int N, class Ring>
NStepReturn<N> n_step_return(const Ring& ring, std::int64_t p, const NStep& steps) {
  NStepReturn<N> out;
  const auto& first = ring.at(p);
  out.shared = ring.reward(first);
  std::array<bool, N> follows;  // slot present in s and in every state of the walk so far
  for (int i = 0; i < N; ++i) {
    out.slots[static_cast<std::size_t>(i)] = ring.reward(first, i);
    follows[static_cast<std::size_t>(i)] = ring.present(first, i);
  }
  double discount = 1.0;
  std::int64_t at = p;  // the walk's current state s_{t+m−1}; its transition is consumed
  int m = 0;
  for (;;) {
    ++m;
    const auto& from = ring.at(at);
    const auto& next = ring.at(ring.after(at));  // s_{t+m}
    if (ring.done(from)) {
      out.done = true;
      break;
    }
    for (int i = 0; i < N; ++i) {
      if (follows[static_cast<std::size_t>(i)] && !ring.present(next, i)) follows[static_cast<std::size_t>(i)] = false;
    }
    // Stops at n steps, or at the episode's last stored state (no transition leaves it).
    if (m == steps.n || !ring.has_next(next)) break;
    at = ring.after(at);
    discount *= steps.gamma;
    out.shared += discount * ring.reward(next);
    for (int i = 0; i < N; ++i) {
      if (follows[static_cast<std::size_t>(i)]) out.slots[static_cast<std::size_t>(i)] += discount * ring.reward(next, i);
    }
  }
  out.bootstrap = ring.after(at);
  for (int i = 0; i < N; ++i) {
    out.bootstrap_steps[static_cast<std::size_t>(i)] =
        !out.done && follows[static_cast<std::size_t>(i)] ? static_cast<std::uint8_t>(m) : 0;
  }
  return out;
}

}  // namespace detail
}  // namespace grl
