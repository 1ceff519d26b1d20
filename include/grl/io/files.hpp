#pragma once
// Whole-file reads sized from the file itself, and atomic writes: the content goes to a
// temporary file of its own (named after the process and a counter, so concurrent writers of
// the same path never share one), is flushed, then renamed over the target. A reader sees
// the old file or the new one, never half of one (rename is atomic on POSIX within one
// filesystem); on failure the temporary file is removed and the target is untouched.

#include <grl/io/binary.hpp>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

namespace grl::io {

/// The whole file; the buffer is sized from the file's real size, nothing else.
inline std::vector<std::byte> read_file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw CheckpointError("cannot open '" + path.string() + "' for reading: " + std::strerror(errno));
  }
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::streamoff>(in.tellg());
  if (size < 0) throw CheckpointError("cannot determine the size of '" + path.string() + "'");
  in.seekg(0, std::ios::beg);
  std::vector<std::byte> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), size);
  if (in.gcount() != size) {
    throw CheckpointError("short read of '" + path.string() + "': " + std::to_string(in.gcount()) +
                          " of " + std::to_string(size) + " bytes");
  }
  return bytes;
}

/// A temporary name next to `path` that no other writer (process or thread) uses.
inline std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  static std::atomic<unsigned long> counter{0};
  std::filesystem::path tmp = path;
  tmp += ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
  return tmp;
}

/// Writes the pieces, in order, to a temporary file, flushes, then renames it over `path`.
inline void write_file_atomic(const std::filesystem::path& path,
                              std::span<const std::span<const std::byte>> pieces) {
  const std::filesystem::path tmp = temporary_path_for(path);
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) {
      throw std::runtime_error("cannot open '" + tmp.string() + "' for writing: " + std::strerror(errno));
    }
    std::size_t written = 0, total = 0;
    for (const auto& piece : pieces) {
      total += piece.size();
      if (!piece.empty()) written += std::fwrite(piece.data(), 1, piece.size(), f);
    }
    const bool ok = written == total && std::fflush(f) == 0;
    if (std::fclose(f) != 0 || !ok) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw std::runtime_error("writing '" + tmp.string() + "' failed after " + std::to_string(written) +
                               " of " + std::to_string(total) + " bytes");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error("cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
  }
}

inline void write_file_atomic(const std::filesystem::path& path, std::span<const std::byte> bytes) {
  write_file_atomic(path, std::span<const std::span<const std::byte>>(&bytes, 1));
}

inline void write_file_atomic(const std::filesystem::path& path, std::string_view text) {
  write_file_atomic(path, std::as_bytes(std::span<const char>(text.data(), text.size())));
}

}  // namespace grl::io
