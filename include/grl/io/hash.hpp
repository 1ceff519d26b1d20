#pragma once
// FNV-1a (64 bit) and its fixed-width hex form: stable across builds and platforms, unlike
// std::hash, so it can name cache directories and guard checkpoint payloads.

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

}  // namespace grl::io
