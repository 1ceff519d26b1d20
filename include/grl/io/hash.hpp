#pragma once
// FNV-1a (64 bit) and its fixed-width hex form: stable across builds and platforms, unlike
// std::hash, so it can name cache directories and guard checkpoint payloads. CRC-32, the
// checksum ZIP archives (and so NumPy's .npz files) require of every entry.

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>

namespace grl::io {

inline constexpr std::uint64_t fnv1a64_offset = 0xcbf29ce484222325ULL;

/// 64-bit FNV-1a over bytes, continuing from `hash`.
inline std::uint64_t fnv1a64(std::span<const std::byte> bytes, std::uint64_t hash = fnv1a64_offset) {
  for (std::byte b : bytes) {
    hash ^= static_cast<std::uint64_t>(b);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

/// The same hash over the characters of a string.
inline std::uint64_t fnv1a64(std::string_view text, std::uint64_t hash = fnv1a64_offset) {
  return fnv1a64(std::as_bytes(std::span<const char>(text.data(), text.size())), hash);
}

/// Sixteen lower-case hex digits, zero-padded.
inline std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

namespace detail {
inline constexpr std::array<std::uint32_t, 256> crc32_table = [] {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}();
}  // namespace detail

/// CRC-32 as ZIP, gzip and PNG define it (reflected polynomial 0xEDB88320, initial value and
/// final XOR 0xFFFFFFFF): crc32("123456789") == 0xCBF43926. Pass a previous result as `crc`
/// to continue over more bytes.
inline std::uint32_t crc32(std::span<const std::byte> bytes, std::uint32_t crc = 0) {
  crc = ~crc;
  for (std::byte b : bytes) crc = detail::crc32_table[(crc ^ static_cast<std::uint32_t>(b)) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

/// The same checksum over the characters of a string.
inline std::uint32_t crc32(std::string_view text, std::uint32_t crc = 0) {
  return crc32(std::as_bytes(std::span<const char>(text.data(), text.size())), crc);
}

}  // namespace grl::io
