#pragma once
// 0/1 bytes (an observation's adjacency and mask) packed into 64-bit words and back, as the
// replay stores them: bit k of the stream is byte k of the source, words little-endian, so
// bit k sits in word k / 64 at position k % 64. The replay's checkpoints hold these words as
// they are, so the layout must not change.

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace grl::bits {

/// Words needed for `count` bits.
template <int count>
using Words = std::array<std::uint64_t, (count + 63) / 64>;

/// Bit k of `words`.
template <std::size_t W>
bool test(const std::array<std::uint64_t, W>& words, int k) {
  return ((words[static_cast<std::size_t>(k >> 6)] >> (k & 63)) & 1U) != 0;
}

/// Bit k of `words` = (src[k] != 0), for k < count; the bits beyond are 0.
/// Eight bytes at a time (SWAR).
template <int count>
void pack(const std::uint8_t* src, Words<count>& words) {
  auto* out = reinterpret_cast<unsigned char*>(words.data());
  std::memset(out, 0, words.size() * 8);
  int k = 0;
  for (; k + 8 <= count; k += 8) {
    std::uint64_t x;
    std::memcpy(&x, src + k, 8);
    // 0x80 in every byte that is nonzero, then 0x01 ...
    x = ((((x & 0x7f7f7f7f7f7f7f7fULL) + 0x7f7f7f7f7f7f7f7fULL) | x) & 0x8080808080808080ULL) >> 7;
    // ... gathered into one byte: byte i → bit i (no two partial products collide).
    out[k / 8] = static_cast<unsigned char>((x * 0x0102040810204080ULL) >> 56);
  }
  if constexpr (count % 8 != 0) {
    for (; k < count; ++k) words[k >> 6] |= static_cast<std::uint64_t>(src[k] != 0) << (k & 63);
  }
}

/// dst[k] = bit k of `words` (0 or 1), for k < count.
template <int count>
void unpack(const Words<count>& words, std::uint8_t* dst) {
  // Each byte of the words spread to eight 0/1 bytes by one table lookup.
  static constexpr auto spread = [] {
    std::array<std::uint64_t, 256> t{};
    for (unsigned v = 0; v < 256; ++v) {
      for (unsigned i = 0; i < 8; ++i) t[v] |= static_cast<std::uint64_t>((v >> i) & 1U) << (8 * i);
    }
    return t;
  }();
  const auto* in = reinterpret_cast<const unsigned char*>(words.data());
  int k = 0;
  for (; k + 8 <= count; k += 8) std::memcpy(dst + k, &spread[in[k / 8]], 8);
  if constexpr (count % 8 != 0) {
    for (; k < count; ++k) dst[k] = static_cast<std::uint8_t>((words[k >> 6] >> (k & 63)) & 1U);
  }
}

}  // namespace grl::bits
