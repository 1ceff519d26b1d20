#pragma once
// Little-endian byte buffers for checkpoints: a writer that appends plain values, and a
// reader that checks every length against the bytes that are really there (so a corrupt
// length can never make us allocate or read past the file).

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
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

}  // namespace grl::io
