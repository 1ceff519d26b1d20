#pragma once
// The versioned binary checkpoint container. Layout (little-endian):
//
//   offset  size  field
//        0     8  magic "GRLCKPT\0"
//        8     4  format version (u32, currently 1)
//       12     4  reserved, 0
//       16     8  payload length in bytes (u64): everything after this 32-byte header
//       24     8  FNV-1a 64 of the payload
//       32     -  payload: shape signature (u64 length + bytes), section count (u64), then
//                 per section: name (u64 length + bytes), data length (u64), data
//
// The shape signature is the network's (GraphQNetwork::shape_signature()); loading into
// another network fails with the first shape element that differs. Every length is checked
// against the bytes actually present before it is used, so a corrupt file can make us
// allocate at most its own size. Writes go through a temp file and a rename.

#include <grl/io/binary.hpp>
#include <grl/io/files.hpp>
#include <grl/io/hash.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <cstdint>
#include <filesystem>
#include <iterator>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace grl::io {

inline constexpr char checkpoint_magic[8] = {'G', 'R', 'L', 'C', 'K', 'P', 'T', '\0'};
inline constexpr std::uint32_t checkpoint_format_version = 1;
inline constexpr std::size_t checkpoint_header_size = 32;
inline constexpr std::size_t checkpoint_max_name_length = 256;
inline constexpr std::size_t checkpoint_max_signature_length = 1 << 16;

namespace detail {

/// Shape signatures are split at these characters into elements ("N=40", "Dense 8x32 ...").
inline std::vector<std::string> signature_elements(std::string_view s) {
  std::vector<std::string> out;
  std::string current;
  for (char c : s) {
    if (c == '<' || c == '>' || c == '[' || c == ']' || c == '|' || c == ',' || c == ';') {
      if (!current.empty()) out.push_back(std::move(current));
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  if (!current.empty()) out.push_back(std::move(current));
  return out;
}

}  // namespace detail

/// "" when equal, else a sentence naming the first differing shape element. `elements` are
/// the network's, with `.text` (the element) and `.layer` (the layer it describes, or ""), as
/// its walk gives them (GraphQNetwork::shape_elements); the sentence names that layer.
template <class Elements>
std::string describe_shape_difference(std::string_view in_file, std::string_view expected, const Elements& elements) {
  if (in_file == expected) return {};
  const auto a = detail::signature_elements(in_file);
  std::size_t i = 0;
  auto b = std::begin(elements);
  const auto end = std::end(elements);
  while (i < a.size() && b != end && a[i] == b->text) ++i, ++b;
  auto of_layer = [&] { return b->layer.empty() ? std::string() : " (layer " + b->layer + ")"; };
  std::string what;
  if (i < a.size() && b != end) {
    what = "shape element " + std::to_string(i) + " differs: '" + a[i] + "' in the file, '" + b->text +
           "' in this network" + of_layer();
  } else if (i < a.size()) {
    what = "the file's network has an extra element " + std::to_string(i) + " '" + a[i] + "'";
  } else if (b != end) {
    what = "this network has an extra element " + std::to_string(i) + " '" + b->text + "'" + of_layer();
  } else {
    what = "the signatures differ in their punctuation";
  }
  return what + " (file: " + std::string(in_file) + "; network: " + std::string(expected) + ")";
}

/// As above for a network known by its signature only (its elements split from it).
inline std::string describe_shape_difference(std::string_view in_file, std::string_view expected) {
  struct Element {
    std::string text, layer;
  };
  std::vector<Element> elements;
  for (auto& e : detail::signature_elements(expected)) elements.push_back({std::move(e), {}});
  return describe_shape_difference(in_file, expected, elements);
}

class CheckpointWriter {
 public:
  explicit CheckpointWriter(std::string shape_signature)
      : signature_(std::move(shape_signature)) {}

  /// Starts a new named section and returns its writer (valid until the next section()).
  ByteWriter& section(std::string name) {
    if (name.empty() || name.size() > checkpoint_max_name_length) {
      throw std::invalid_argument("checkpoint section name '" + name + "' must have 1 to " +
                                  std::to_string(checkpoint_max_name_length) + " characters");
    }
    for (const auto& s : sections_) {
      if (s.first == name) {
        throw std::invalid_argument("checkpoint section '" + name + "' written twice");
      }
    }
    sections_.emplace_back(std::move(name), ByteWriter{});
    return sections_.back().second;
  }

  /// The whole file in memory.
  std::vector<std::byte> serialise() const {
    const Layout layout(*this);
    std::vector<std::byte> out;
    out.reserve(layout.total);
    for (const auto& piece : layout.pieces) out.insert(out.end(), piece.begin(), piece.end());
    return out;
  }

  /// Writes the file atomically, straight from the sections (a replay section can be
  /// hundreds of MB: it is not copied again).
  void save(const std::filesystem::path& path) const {
    const Layout layout(*this);
    write_file_atomic(path, layout.pieces);
  }

 private:
  /// The file as pieces: header, signature and section count, then per section its name and
  /// length, then its data (a view, not a copy).
  struct Layout {
    ByteWriter header, lead;
    std::vector<ByteWriter> section_heads;
    std::vector<std::span<const std::byte>> pieces;
    std::size_t total = 0;

    explicit Layout(const CheckpointWriter& w) : section_heads(w.sections_.size()) {
      lead.put_string(w.signature_);
      lead.put<std::uint64_t>(w.sections_.size());
      pieces.push_back({});  // the header, once the checksum is known
      pieces.push_back(lead.bytes());
      for (std::size_t i = 0; i < w.sections_.size(); ++i) {
        const auto& [name, data] = w.sections_[i];
        section_heads[i].put_string(name);
        section_heads[i].put<std::uint64_t>(data.size());
        pieces.push_back(section_heads[i].bytes());
        pieces.push_back(data.bytes());
      }
      std::uint64_t length = 0;
      std::uint64_t checksum = fnv1a64_offset;
      for (std::size_t i = 1; i < pieces.size(); ++i) {
        length += pieces[i].size();
        checksum = fnv1a64(pieces[i], checksum);
      }
      header.append(checkpoint_magic, sizeof checkpoint_magic);
      header.put<std::uint32_t>(checkpoint_format_version);
      header.put<std::uint32_t>(0);
      header.put<std::uint64_t>(length);
      header.put<std::uint64_t>(checksum);
      pieces[0] = header.bytes();
      total = checkpoint_header_size + static_cast<std::size_t>(length);
    }
  };

  std::string signature_;
  std::vector<std::pair<std::string, ByteWriter>> sections_;
};

class CheckpointReader {
 public:
  static CheckpointReader from_file(const std::filesystem::path& path) {
    return CheckpointReader(read_file_bytes(path), "checkpoint '" + path.string() + "'");
  }

  /// Validates header, length and checksum, then indexes the sections (views into bytes).
  CheckpointReader(std::vector<std::byte> bytes, std::string what)
      : bytes_(std::move(bytes)), what_(std::move(what)) {
    if (bytes_.size() < checkpoint_header_size) {
      fail("truncated: " + std::to_string(bytes_.size()) + " bytes, a header needs " +
           std::to_string(checkpoint_header_size));
    }
    ByteReader header(std::span<const std::byte>(bytes_).first(checkpoint_header_size), what_);
    auto magic = header.take(sizeof checkpoint_magic, "magic");
    if (std::memcmp(magic.data(), checkpoint_magic, sizeof checkpoint_magic) != 0) {
      fail("not a grl checkpoint: bad magic (expected \"GRLCKPT\")");
    }
    const auto version = header.get<std::uint32_t>("format version");
    if (version != checkpoint_format_version) {
      fail("format version " + std::to_string(version) + ", this build reads version " +
           std::to_string(checkpoint_format_version));
    }
    header.get<std::uint32_t>("reserved");
    const auto length = header.get<std::uint64_t>("payload length");
    const auto checksum = header.get<std::uint64_t>("checksum");
    const std::size_t present = bytes_.size() - checkpoint_header_size;
    if (length != present) {
      fail((length > present ? "truncated: the header announces " : "trailing bytes: the header announces ") +
           std::to_string(length) + " payload bytes, the file holds " + std::to_string(present));
    }
    auto payload = std::span<const std::byte>(bytes_).subspan(checkpoint_header_size);
    const auto actual = fnv1a64(payload);
    if (actual != checksum) {
      fail("checksum mismatch (file corrupt): header says " + hex(checksum) +
           ", payload hashes to " + hex(actual));
    }
    ByteReader body(payload, what_);
    signature_ = body.get_string("shape signature", checkpoint_max_signature_length);
    const auto count = body.get<std::uint64_t>("section count");
    // Each section needs at least 16 bytes of lengths: bounds the index before we reserve it.
    if (count > body.remaining() / 16) {
      fail("section count " + std::to_string(count) + " cannot fit in the " +
           std::to_string(body.remaining()) + " payload bytes left");
    }
    sections_.reserve(static_cast<std::size_t>(count));
    for (std::uint64_t i = 0; i < count; ++i) {
      auto name = body.get_string("section name", checkpoint_max_name_length);
      const auto n = body.get<std::uint64_t>("length of section '" + name + "'");
      auto data = body.take(static_cast<std::size_t>(std::min<std::uint64_t>(n, SIZE_MAX)),
                            "section '" + name + "'");
      sections_.emplace_back(std::move(name), data);
    }
    if (body.remaining() != 0) {
      fail(std::to_string(body.remaining()) + " unparsed bytes after the last section");
    }
  }

  // Sections are views into bytes_: moving keeps the buffer, copying would not.
  CheckpointReader(CheckpointReader&&) noexcept = default;
  CheckpointReader& operator=(CheckpointReader&&) noexcept = default;
  CheckpointReader(const CheckpointReader&) = delete;
  CheckpointReader& operator=(const CheckpointReader&) = delete;

  const std::string& shape_signature() const { return signature_; }

  /// Throws CheckpointError naming the first differing shape when the signatures differ.
  void require_shape(std::string_view expected) const {
    const auto diff = describe_shape_difference(signature_, expected);
    if (!diff.empty()) fail("holds a network of another shape: " + diff);
  }
  /// As above with the network's elements (see describe_shape_difference): the error names
  /// the differing layer.
  template <class Elements>
  void require_shape(std::string_view expected, const Elements& elements) const {
    const auto diff = describe_shape_difference(signature_, expected, elements);
    if (!diff.empty()) fail("holds a network of another shape: " + diff);
  }

  bool has(std::string_view name) const {
    return std::any_of(sections_.begin(), sections_.end(),
                       [&](const auto& s) { return s.first == name; });
  }

  ByteReader section(std::string_view name) const {
    for (const auto& [n, data] : sections_) {
      if (n == name) return ByteReader(data, what_ + " section '" + n + "'");
    }
    fail("has no section '" + std::string(name) + "'");
  }

  /// Reads a section that must hold exactly out.size() values of T.
  template <TriviallyCopyable T>
  void read_exact(std::string_view name, std::span<T> out) const {
    auto r = section(name);
    if (r.remaining() != out.size_bytes()) {
      fail("section '" + std::string(name) + "' has " + std::to_string(r.remaining()) +
           " bytes, expected " + std::to_string(out.size_bytes()) + " (" +
           std::to_string(out.size()) + " values of " + std::to_string(sizeof(T)) + " bytes)");
    }
    r.get_span(out, name);
  }

  const std::string& what() const { return what_; }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw CheckpointError(what_ + ": " + message);
  }
  static std::string hex(std::uint64_t v) { return "0x" + hex16(v); }

  std::vector<std::byte> bytes_;
  std::string what_;
  std::string signature_;
  std::vector<std::pair<std::string, std::span<const std::byte>>> sections_;
};

}  // namespace grl::io
