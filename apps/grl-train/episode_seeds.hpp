#pragma once
// The SUMO seeds of a run's episodes: the phases of a run and the seed of each episode.

#include <grl/sumo/seed.hpp>

#include <cstdint>

namespace grl::train {

/// Where a training run is; stored as one byte (0, 1) in the checkpoint and mixed into the
/// episodes' SUMO seeds.
enum class Phase : std::uint8_t { training = 0, testing = 1 };

/// SUMO's seed for an episode: a function of the run seed, the phase and the episode number
/// only, so a resumed run draws the same traffic (splitmix64 finaliser).
inline std::uint64_t episode_seed(std::uint64_t run_seed, Phase phase, std::int64_t episode) {
  std::uint64_t z = run_seed * 0x9e3779b97f4a7c15ULL + static_cast<std::uint64_t>(phase) * 0x632be59bd9b4e019ULL +
                    static_cast<std::uint64_t>(episode);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// The seed SUMO runs an episode of seed `seed` with (the environment's fold, grl/sumo/seed.hpp).
inline std::uint64_t sumo_episode_seed(std::uint64_t seed) { return static_cast<std::uint64_t>(sumo::sumo_seed(seed)); }

}  // namespace grl::train
