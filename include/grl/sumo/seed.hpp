#pragma once
// SUMO's --seed is an int: how grl's 64-bit seeds are folded into it.

#include <cstdint>

namespace grl::sumo {

/// The --seed SUMO runs with for the 64-bit `seed` (deterministic, in [0, 2147483646]).
inline int sumo_seed(std::uint64_t seed) { return static_cast<int>(seed % 2147483647ull); }

}  // namespace grl::sumo
