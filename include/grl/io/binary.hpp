#pragma once
// Little-endian byte buffers for checkpoints: a writer that appends plain values, a reader
// that checks every length against the bytes that are really there (so a corrupt length can
// never make us allocate or read past the file), FNV-1a, and whole-file read / atomic write.

#include <bit>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace grl::io {

static_assert(std::endian::native == std::endian::little,
              "grl::io: the checkpoint format is little-endian; big-endian hosts are not supported");

/// Any problem with a checkpoint file: its message says what was found and what was expected.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// 64-bit FNV-1a over bytes, continuing from `hash`.
inline std::uint64_t fnv1a64(std::span<const std::byte> bytes,
                             std::uint64_t hash = 0xcbf29ce484222325ULL) {
  for (std::byte b : bytes) {
    hash ^= static_cast<std::uint64_t>(b);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

template <class T>
concept TriviallyCopyable = std::is_trivially_copyable_v<T>;

class ByteWriter {
 public:
  template <TriviallyCopyable T>
  void put(const T& value) {
    append(&value, sizeof(T));
  }
  template <TriviallyCopyable T>
  void put_span(std::span<const T> values) {
    append(values.data(), values.size_bytes());
  }
  /// A length-prefixed (u64) string.
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    append(s.data(), s.size());
  }
  void append(const void* data, std::size_t n) {
    const auto* p = static_cast<const std::byte*>(data);
    bytes_.insert(bytes_.end(), p, p + n);
  }
  void reserve(std::size_t n) { bytes_.reserve(n); }
  std::span<const std::byte> bytes() const { return bytes_; }
  std::vector<std::byte>& buffer() { return bytes_; }
  std::size_t size() const { return bytes_.size(); }

 private:
  std::vector<std::byte> bytes_;
};

class ByteReader {
 public:
  /// `what` names the thing being read, for error messages ("checkpoint 'run.ckpt'").
  ByteReader(std::span<const std::byte> bytes, std::string what)
      : bytes_(bytes), what_(std::move(what)) {}

  template <TriviallyCopyable T>
  T get(std::string_view field) {
    T value;
    std::memcpy(&value, take(sizeof(T), field).data(), sizeof(T));
    return value;
  }
  /// Fills `out` exactly; the caller sized it from something it trusts (its own network).
  template <TriviallyCopyable T>
  void get_span(std::span<T> out, std::string_view field) {
    std::memcpy(out.data(), take(out.size_bytes(), field).data(), out.size_bytes());
  }
  /// A length-prefixed string of at most `max_length` bytes.
  std::string get_string(std::string_view field, std::size_t max_length) {
    const auto n = get<std::uint64_t>(field);
    if (n > max_length) {
      throw CheckpointError(what_ + ": " + std::string(field) + " has length " +
                            std::to_string(n) + ", expected at most " +
                            std::to_string(max_length));
    }
    auto view = take(static_cast<std::size_t>(n), field);
    return {reinterpret_cast<const char*>(view.data()), view.size()};
  }
  /// The next n bytes as a view (n checked against what is left).
  std::span<const std::byte> take(std::size_t n, std::string_view field) {
    if (n > remaining()) {
      throw CheckpointError(what_ + ": truncated while reading " + std::string(field) +
                            ": needs " + std::to_string(n) + " bytes at offset " +
                            std::to_string(pos_) + ", only " + std::to_string(remaining()) +
                            " left");
    }
    auto view = bytes_.subspan(pos_, n);
    pos_ += n;
    return view;
  }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  std::size_t position() const { return pos_; }
  const std::string& what() const { return what_; }

 private:
  std::span<const std::byte> bytes_;
  std::size_t pos_ = 0;
  std::string what_;
};

/// The whole file; the buffer is sized from the file's real size, nothing else.
inline std::vector<std::byte> read_file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw CheckpointError("cannot open '" + path.string() + "' for reading: " +
                          std::strerror(errno));
  }
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::streamoff>(in.tellg());
  if (size < 0) throw CheckpointError("cannot determine the size of '" + path.string() + "'");
  in.seekg(0, std::ios::beg);
  std::vector<std::byte> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), size);
  if (in.gcount() != size) {
    throw CheckpointError("short read of '" + path.string() + "': " +
                          std::to_string(in.gcount()) + " of " + std::to_string(size) + " bytes");
  }
  return bytes;
}

/// Writes the pieces, in order, to `<path>.tmp`, flushes, then renames over `path`: a reader
/// sees the old file or the new one, never a half-written one (rename is atomic on POSIX
/// within one filesystem).
inline void write_file_atomic(const std::filesystem::path& path,
                              std::span<const std::span<const std::byte>> pieces) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) {
      throw std::runtime_error("cannot open '" + tmp.string() + "' for writing: " +
                               std::strerror(errno));
    }
    std::size_t written = 0, total = 0;
    for (const auto& piece : pieces) {
      total += piece.size();
      if (!piece.empty()) written += std::fwrite(piece.data(), 1, piece.size(), f);
    }
    const bool ok = written == total && std::fflush(f) == 0;
    if (std::fclose(f) != 0 || !ok) {
      std::filesystem::remove(tmp);
      throw std::runtime_error("writing '" + tmp.string() + "' failed after " +
                               std::to_string(written) + " of " + std::to_string(total) +
                               " bytes");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw std::runtime_error("cannot rename '" + tmp.string() + "' to '" + path.string() +
                             "': " + ec.message());
  }
}

inline void write_file_atomic(const std::filesystem::path& path, std::span<const std::byte> bytes) {
  write_file_atomic(path, std::span<const std::span<const std::byte>>(&bytes, 1));
}

}  // namespace grl::io
