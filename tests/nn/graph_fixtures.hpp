#pragma once
// Random graph observations for tests: symmetric adjacency with self-loops on present nodes,
// some empty slots (zero row, no edges, mask 0).

#include <grl/graph/observation.hpp>
#include <grl/core/rng.hpp>

namespace grl_test {

template <int N, int F, class Scalar>
grl::GraphObservation<N, F, Scalar> random_observation(grl::Rng& rng, double density, double empty = 0.2) {
  grl::GraphObservation<N, F, Scalar> obs;
  bool present[N];
  for (int i = 0; i < N; ++i) present[i] = rng.uniform01() >= empty;
  for (int i = 0; i < N; ++i) {
    if (!present[i]) continue;
    obs.adjacency(i, i) = 1;
    obs.mask[i] = rng.uniform01() < 0.5 ? 1 : 0;
    for (int f = 0; f < F; ++f) obs.features(i, f) = static_cast<Scalar>(rng.uniform(-1, 1));
    for (int j = 0; j < i; ++j)
      if (present[j] && rng.uniform01() < density) obs.adjacency(i, j) = obs.adjacency(j, i) = 1;
  }
  return obs;
}

}  // namespace grl_test
