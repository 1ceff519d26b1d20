#pragma once
// Pearson's χ² statistic of sampling counts, for the replay's frequency tests.

#include <cstdint>
#include <map>

namespace grl_test {

/// Pearson's χ² of observed counts against expected probabilities (over `draws` draws).
inline double chi_squared(const std::map<std::int64_t, long>& counts, const std::map<std::int64_t, double>& probability,
                   long draws) {
  double chi2 = 0;
  for (const auto& [position, p] : probability) {
    const double expected = p * static_cast<double>(draws);
    const auto it = counts.find(position);
    const double observed = it == counts.end() ? 0.0 : static_cast<double>(it->second);
    chi2 += (observed - expected) * (observed - expected) / expected;
  }
  return chi2;
}

}  // namespace grl_test
