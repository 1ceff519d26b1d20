// Known-answer tests of grl::Rng: SplitMix64, xoshiro256** and the seeding that joins them,
// plus the float and integer mappings, so that initial weights, exploration and replay
// sampling draw the same numbers on every compiler and standard library.
//
// Where the numbers come from: SplitMix64 from seed 1234567 is the published sequence (e.g.
// Rosetta Code, "Pseudo-random numbers/Splitmix64"); xoshiro256** from the state {1, 2, 3, 4}
// is the output of the reference implementation (Blackman & Vigna, xoshiro256starstar.c). All
// constants below were computed independently of grl by this transcription of the reference
// C code into Python (integers masked to 64 bits):
//
//   M = 2**64 - 1
//   def splitmix64(x):  # returns (x, output), as splitmix64.c's next()
//       x = (x + 0x9E3779B97F4A7C15) & M; z = x
//       z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M
//       z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M
//       return x, z ^ (z >> 31)
//   def rotl(x, k): return ((x << k) | (x >> (64 - k))) & M
//   def xoshiro(s):     # xoshiro256starstar.c's next(), s updated in place
//       r = (rotl((s[1] * 5) & M, 7) * 9) & M; t = (s[1] << 17) & M
//       s[2] ^= s[0]; s[3] ^= s[1]; s[1] ^= s[2]; s[0] ^= s[3]; s[2] ^= t; s[3] = rotl(s[3], 45)
//       return r
//   seeded state of Rng(seed): four splitmix64 outputs from seed; uniform01: (x >> 11) / 2**53;
//   below(n): (x * n) >> 64.

#include <grl/core/rng.hpp>

#include <doctest/doctest.h>

#include <array>
#include <cstdint>

namespace {
using u64 = std::uint64_t;
}  // namespace

TEST_CASE("SplitMix64 from seed 1234567 gives the published sequence") {
  const std::array<u64, 5> expected = {6457827717110365317ULL, 3203168211198807973ULL, 9817491932198370423ULL,
                                       4593380528125082431ULL, 16408922859458223821ULL};
  u64 x = 1234567;
  for (const u64 e : expected) CHECK(grl::Rng::splitmix64(x) == e);
}

TEST_CASE("xoshiro256** from the state {1, 2, 3, 4} gives the reference implementation's outputs") {
  const std::array<u64, 8> expected = {11520ULL,
                                       0ULL,
                                       1509978240ULL,
                                       1215971899390074240ULL,
                                       1216172134540287360ULL,
                                       607988272756665600ULL,
                                       16172922978634559625ULL,
                                       8476171486693032832ULL};
  grl::Rng rng = grl::Rng::from_state({1, 2, 3, 4});
  for (const u64 e : expected) CHECK(rng() == e);
}

TEST_CASE("Rng(seed) is xoshiro256** started from four SplitMix64 outputs of the seed") {
  SUBCASE("seed 1234567: the state is the SplitMix64 sequence above") {
    grl::Rng seeded(1234567);
    grl::Rng explicit_state = grl::Rng::from_state(
        {6457827717110365317ULL, 3203168211198807973ULL, 9817491932198370423ULL, 4593380528125082431ULL});
    const std::array<u64, 6> expected = {3504822795582309479ULL,  1819558768956484042ULL,  1250851346055027673ULL,
                                         16940231675099994102ULL, 11585879347611423030ULL, 8134400763355999650ULL};
    for (const u64 e : expected) {
      CHECK(seeded() == e);
      CHECK(explicit_state() == e);
    }
  }
  SUBCASE("seed 0 (the default) is well mixed too") {
    grl::Rng rng;
    const std::array<u64, 6> expected = {11091344671253066420ULL, 13793997310169335082ULL, 1900383378846508768ULL,
                                         7684712102626143532ULL,  13521403990117723737ULL, 18442103541295991498ULL};
    for (const u64 e : expected) CHECK(rng() == e);
  }
  SUBCASE("reseed restarts the stream") {
    grl::Rng rng(99);
    (void)rng();
    rng.reseed(1234567);
    CHECK(rng() == 3504822795582309479ULL);
  }
}

TEST_CASE("uniform01 and below map the raw outputs exactly") {
  // Seed 42's first three raw outputs are 1546998764402558742, 6990951692964543102 and
  // 12544586762248559009; the values below are those mapped (hexadecimal floats: exact).
  SUBCASE("uniform01 = (x >> 11) * 2^-53") {
    grl::Rng rng(42);
    CHECK(rng.uniform01() == 0x1.5780b2e0c2ec0p-4);
    CHECK(rng.uniform01() == 0x1.84136619b444ep-2);
    CHECK(rng.uniform01() == 0x1.5c2ea66473c93p-1);
  }
  SUBCASE("below(n) = (x * n) >> 64") {
    grl::Rng rng(42);
    CHECK(rng.below(10) == 0);
    CHECK(rng.below(10) == 3);
    CHECK(rng.below(10) == 6);
    grl::Rng again(42);
    CHECK(again.below(1000003) == 83863);
    CHECK(again.below(1000003) == 378981);
    CHECK(again.below(1000003) == 680045);
  }
}
