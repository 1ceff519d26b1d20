#pragma once
// Collision onsets per slot, from SUMO's list of the vehicles colliding in the last step: what
// every scenario's collision count and collision reward term read.

#include <grl/sumo/backend.hpp>

#include <array>
#include <cstddef>

namespace grl::sumo {

/// A slot counts when SUMO reports its vehicle colliding and did not in the step before: a
/// crash that lasts several steps counts once, a two-car crash counts 2.
template <int N>
class CollisionCounter {
 public:
  void clear() {
    colliding_.fill(false);
    any_ = false;
  }

  /// Reads the last step's colliding vehicles through `Backend` (their ID list only when there
  /// are any: the list allocates), maps each to its slot with `find_slot(id)` (-1: none of
  /// ours) and sets `collided[s]` at each onset. `colliding` gets SUMO's count; returns the onsets.
  template <class Backend, class FindSlot>
  int update(FindSlot&& find_slot, std::array<bool, static_cast<std::size_t>(N)>& collided, int& colliding) {
    colliding = Backend::Simulation::getCollidingVehiclesNumber();
    if (colliding == 0) {
      if (any_) colliding_.fill(false);
      any_ = false;
      return 0;
    }
    std::array<bool, static_cast<std::size_t>(N)> now{};
    for (const auto& id : Backend::Simulation::getCollidingVehiclesIDList()) {
      const int s = find_slot(id);
      if (s >= 0) now[static_cast<std::size_t>(s)] = true;
    }
    int fresh = 0;
    for (std::size_t s = 0; s < now.size(); ++s) {
      collided[s] = now[s] && !colliding_[s];
      fresh += collided[s] ? 1 : 0;
    }
    colliding_ = now;
    any_ = true;
    return fresh;
  }

 private:
  std::array<bool, static_cast<std::size_t>(N)> colliding_{};
  bool any_ = false;
};

}  // namespace grl::sumo
