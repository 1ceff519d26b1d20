#pragma once
// A small seeded generator with our own float mapping: std::uniform_real_distribution is
// not specified bit-for-bit, so initial weights would differ between standard libraries.

#include <array>
#include <cstdint>

namespace grl {

/// xoshiro256** (Blackman & Vigna, 2018), seeded through SplitMix64 so any 64-bit seed,
/// including 0, gives a well-mixed state. Satisfies std::uniform_random_bit_generator.
class Rng {
 public:
  using result_type = std::uint64_t;

  explicit Rng(std::uint64_t seed = 0) noexcept { reseed(seed); }

  /// A generator whose xoshiro256** state is `state` (not all zero), as the reference
  /// implementation's s[0..3]: for continuing a recorded stream or checking published outputs.
  static Rng from_state(const std::array<std::uint64_t, 4>& state) noexcept {
    Rng r;
    for (int i = 0; i < 4; ++i) r.state_[i] = state[i];
    return r;
  }

  /// The state is the next four SplitMix64 outputs from `seed`.
  void reseed(std::uint64_t seed) noexcept {
    for (auto& s : state_) s = splitmix64(seed);
  }

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return ~result_type{0}; }

  result_type operator()() noexcept {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  /// Uniform in [0, 1) with 53 random bits (exact in double; rounded once to float).
  double uniform01() noexcept { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }

  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform01(); }

  /// Uniform integer in [0, n) for n > 0 (Lemire's multiply-shift; bias < n / 2^64).
  std::uint64_t below(std::uint64_t n) noexcept {
    __extension__ typedef unsigned __int128 u128;  // __extension__: quiet under -Wpedantic
    return static_cast<std::uint64_t>((static_cast<u128>((*this)()) * n) >> 64);
  }

  /// SplitMix64 (Steele, Lea & Flood 2014; Vigna's splitmix64.c): advances x, returns the
  /// next output.
  static std::uint64_t splitmix64(std::uint64_t& x) noexcept {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << k) | (x >> (64 - k));
  }

  std::uint64_t state_[4]{};
};

}  // namespace grl
