#pragma once
// NumPy .npz files without NumPy: a ZIP archive of .npy arrays as numpy.savez writes them
// (stored, uncompressed entries), so numpy.load, and through it PyTorch, reads what grl
// writes.
//
// .npy, format version 1.0: the magic "\x93NUMPY", the version bytes 1 0, the header length
// (u16, little-endian), then the header, a Python dict literal such as
//   {'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }
// padded with spaces and ended by '\n' so that the data starts at a multiple of 64 bytes;
// then the values in C order (row-major), little-endian.
//
// ZIP: per entry a local file header (version 2.0, method 0 = stored, CRC-32, sizes), the
// entry name (the array's name + ".npy") and the .npy bytes; then the central directory and
// its end record. No ZIP64: every entry and the whole archive stay below 4 GiB and there are
// at most 65535 entries (checked). Timestamps are the DOS epoch (1980-01-01 00:00), so the
// same arrays always give the same bytes. Files are written atomically (io/files.hpp).

#include <grl/io/binary.hpp>
#include <grl/io/files.hpp>
#include <grl/io/hash.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <ranges>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace grl::io {

/// The .npy type descriptor of an element type ('<f4' for float), nullptr for a type
/// NpzWriter does not take.
template <class T>
constexpr const char* npy_descr() {
  if constexpr (std::is_same_v<T, float>) return "<f4";
  else if constexpr (std::is_same_v<T, double>) return "<f8";
  else if constexpr (std::is_same_v<T, std::int8_t>) return "|i1";
  else if constexpr (std::is_same_v<T, std::uint8_t>) return "|u1";
  else if constexpr (std::is_same_v<T, std::int32_t>) return "<i4";
  else if constexpr (std::is_same_v<T, std::uint32_t>) return "<u4";
  else if constexpr (std::is_same_v<T, std::int64_t>) return "<i8";
  else if constexpr (std::is_same_v<T, std::uint64_t>) return "<u8";
  else return nullptr;
}

template <class T>
concept NpyScalar = npy_descr<T>() != nullptr;

inline constexpr std::size_t npy_alignment = 64;

/// Python's repr of a shape tuple: "()", "(5,)", "(2, 3)".
inline std::string npy_shape_repr(std::span<const std::size_t> shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

/// The .npy v1.0 header (magic, version, length, dict, padding, '\n') of a C-order array of
/// element type `descr` and `shape`; its size is a multiple of 64.
inline std::string npy_header(std::string_view descr, std::span<const std::size_t> shape) {
  std::string dict = "{'descr': '" + std::string(descr) + "', 'fortran_order': False, 'shape': " +
                     npy_shape_repr(shape) + ", }";
  constexpr std::size_t prefix = 10;  // magic (6), version (2), header length (2)
  const std::size_t unpadded = prefix + dict.size() + 1;
  dict.append((npy_alignment - unpadded % npy_alignment) % npy_alignment, ' ');
  dict.push_back('\n');
  if (dict.size() > std::numeric_limits<std::uint16_t>::max())
    throw std::length_error("npy_header: a header of " + std::to_string(dict.size()) +
                            " bytes for the shape " + npy_shape_repr(shape) +
                            ", expected at most 65535 (format version 1.0)");
  const auto n = static_cast<std::uint16_t>(dict.size());
  std::string out = "\x93NUMPY";
  out.push_back('\x01');
  out.push_back('\x00');
  out.push_back(static_cast<char>(n & 0xFFu));
  out.push_back(static_cast<char>(n >> 8));
  return out + dict;
}

/// Collects named arrays and writes them as one .npz file. Names are 1 to 200 characters of
/// [A-Za-z0-9._-] (numpy.load's keys; the entries are NAME.npy), each used once.
class NpzWriter {
 public:
  /// Adds `values` as an array of `shape` (C order); the shape must hold exactly
  /// values.size() elements. An empty shape is a 0-d array of one value.
  template <std::ranges::contiguous_range R>
    requires NpyScalar<std::ranges::range_value_t<R>>
  void add(std::string name, const R& values, std::vector<std::size_t> shape) {
    using T = std::ranges::range_value_t<R>;
    check_name(name);
    check_unique(name);
    const std::size_t count = std::ranges::size(values);
    std::size_t expected = 1;
    for (std::size_t d : shape) {
      if (d != 0 && expected > std::numeric_limits<std::size_t>::max() / d)
        throw std::length_error("NpzWriter::add('" + name + "'): the shape " + npy_shape_repr(shape) +
                                " overflows the element count");
      expected *= d;
    }
    if (expected != count)
      throw std::invalid_argument("NpzWriter::add('" + name + "'): the shape " + npy_shape_repr(shape) +
                                  " holds " + std::to_string(expected) + " values, given " +
                                  std::to_string(count));
    const std::string header = npy_header(npy_descr<T>(), shape);
    const std::size_t bytes = header.size() + count * sizeof(T);
    if (bytes > max_entry_bytes)
      throw std::length_error("NpzWriter::add('" + name + "'): " + std::to_string(bytes) +
                              " bytes, expected at most " + std::to_string(max_entry_bytes) +
                              " (a ZIP entry without ZIP64)");
    if (entries_.size() == max_entries)
      throw std::length_error("NpzWriter::add('" + name + "'): more than " + std::to_string(max_entries) +
                              " arrays (a ZIP archive without ZIP64)");
    Entry e;
    e.file_name = name + ".npy";
    e.name = std::move(name);
    e.npy.reserve(bytes);
    e.npy.append(header.data(), header.size());
    e.npy.append(std::ranges::data(values), count * sizeof(T));
    e.crc = crc32(e.npy.bytes());
    entries_.push_back(std::move(e));
  }

  /// A one-dimensional array of all values.
  template <std::ranges::contiguous_range R>
    requires NpyScalar<std::ranges::range_value_t<R>>
  void add(std::string name, const R& values) {
    add(std::move(name), values, {static_cast<std::size_t>(std::ranges::size(values))});
  }

  /// The bytes of `text` as a uint8 array (e.g. JSON metadata: bytes(a).decode() in Python).
  void add_text(std::string name, std::string_view text) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(text.data());
    add(std::move(name), std::span<const std::uint8_t>(p, text.size()));
  }

  bool has(std::string_view name) const {
    return std::any_of(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.name == name; });
  }
  std::size_t size() const { return entries_.size(); }

  /// The whole archive in memory.
  std::vector<std::byte> serialise() const {
    const Layout layout(*this);
    std::vector<std::byte> out;
    for (const auto& piece : layout.pieces) out.insert(out.end(), piece.begin(), piece.end());
    return out;
  }

  /// Writes the archive atomically (temporary file + rename): `path` holds the old file or
  /// the new one, never a part.
  void save(const std::filesystem::path& path) const {
    const Layout layout(*this);
    write_file_atomic(path, layout.pieces);
  }

  static constexpr std::size_t max_name_length = 200;
  static constexpr std::size_t max_entries = 0xFFFF;
  static constexpr std::size_t max_entry_bytes = 0xFFFFFFFFu;

 private:
  struct Entry {
    std::string name, file_name;
    ByteWriter npy;
    std::uint32_t crc = 0;
  };

  static constexpr std::uint16_t zip_version = 20;   // 2.0: stored entries, no ZIP64
  static constexpr std::uint16_t dos_time = 0;       // 00:00:00
  static constexpr std::uint16_t dos_date = 0x0021;  // 1980-01-01: (year - 1980) << 9 | month << 5 | day

  static void check_name(const std::string& name) {
    const bool ok_chars = std::all_of(name.begin(), name.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
             c == '_' || c == '-';
    });
    if (name.empty() || name.size() > max_name_length || !ok_chars)
      throw std::invalid_argument("NpzWriter: array name '" + name + "': expected 1 to " +
                                  std::to_string(max_name_length) + " characters of A-Z a-z 0-9 . _ -");
  }
  void check_unique(const std::string& name) const {
    if (has(name)) throw std::invalid_argument("NpzWriter: array '" + name + "' added twice");
  }

  /// The archive as pieces: per entry its local header and its .npy bytes (a view), then
  /// the central directory with the end record.
  struct Layout {
    std::vector<ByteWriter> local;
    ByteWriter directory;
    std::vector<std::span<const std::byte>> pieces;

    explicit Layout(const NpzWriter& w) : local(w.entries_.size()) {
      std::uint64_t offset = 0;
      std::vector<std::uint32_t> offsets;
      for (std::size_t i = 0; i < w.entries_.size(); ++i) {
        const Entry& e = w.entries_[i];
        if (offset > max_entry_bytes)
          throw std::length_error("NpzWriter: entry '" + e.file_name + "' would start at byte " +
                                  std::to_string(offset) + ", beyond the 4 GiB of a ZIP archive without ZIP64");
        offsets.push_back(static_cast<std::uint32_t>(offset));
        ByteWriter& h = local[i];
        h.put<std::uint32_t>(0x04034b50);  // local file header signature
        h.put<std::uint16_t>(zip_version);  // version needed to extract
        put_entry_fields(h, e);
        h.append(e.file_name.data(), e.file_name.size());
        pieces.push_back(h.bytes());
        pieces.push_back(e.npy.bytes());
        offset += h.size() + e.npy.size();
      }
      if (offset > max_entry_bytes)
        throw std::length_error("NpzWriter: the central directory would start at byte " + std::to_string(offset) +
                                ", beyond the 4 GiB of a ZIP archive without ZIP64");
      for (std::size_t i = 0; i < w.entries_.size(); ++i) {
        const Entry& e = w.entries_[i];
        ByteWriter& d = directory;
        d.put<std::uint32_t>(0x02014b50);  // central directory file header signature
        d.put<std::uint16_t>(zip_version);  // version made by (MS-DOS attributes)
        d.put<std::uint16_t>(zip_version);  // version needed to extract
        put_entry_fields(d, e);
        d.put<std::uint16_t>(0);  // comment length
        d.put<std::uint16_t>(0);  // disk number start
        d.put<std::uint16_t>(0);  // internal attributes
        d.put<std::uint32_t>(0);  // external attributes
        d.put<std::uint32_t>(offsets[i]);
        d.append(e.file_name.data(), e.file_name.size());
      }
      const std::size_t directory_size = directory.size();
      const auto count = static_cast<std::uint16_t>(w.entries_.size());
      directory.put<std::uint32_t>(0x06054b50);  // end of central directory signature
      directory.put<std::uint16_t>(0);           // this disk
      directory.put<std::uint16_t>(0);           // disk of the central directory
      directory.put<std::uint16_t>(count);       // entries on this disk
      directory.put<std::uint16_t>(count);       // entries in total
      directory.put<std::uint32_t>(static_cast<std::uint32_t>(directory_size));
      directory.put<std::uint32_t>(static_cast<std::uint32_t>(offset));
      directory.put<std::uint16_t>(0);  // comment length
      pieces.push_back(directory.bytes());
    }

    /// The fields local and central headers share, from the flags to the extra length.
    static void put_entry_fields(ByteWriter& h, const Entry& e) {
      h.put<std::uint16_t>(0);  // flags
      h.put<std::uint16_t>(0);  // method: stored
      h.put<std::uint16_t>(dos_time);
      h.put<std::uint16_t>(dos_date);
      h.put<std::uint32_t>(e.crc);
      h.put<std::uint32_t>(static_cast<std::uint32_t>(e.npy.size()));  // compressed size
      h.put<std::uint32_t>(static_cast<std::uint32_t>(e.npy.size()));  // uncompressed size
      h.put<std::uint16_t>(static_cast<std::uint16_t>(e.file_name.size()));
      h.put<std::uint16_t>(0);  // extra field length
    }
  };

  std::vector<Entry> entries_;
};

}  // namespace grl::io
