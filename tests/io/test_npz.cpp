// The .npz writer: CRC-32 against its published check value, the .npy header byte for byte
// (64-byte alignment, shapes as Python prints them), the ZIP records of an archive read back
// field by field, and bad names, shapes and paths refused with a message naming them.
// tests/train/test_npz_export.py reads a written file back with NumPy.

#include "scratch_dir.hpp"

#include <grl/io/npz.hpp>

#include <doctest/doctest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using grl::io::crc32;
using grl::io::npy_header;
using grl::io::NpzWriter;

namespace {

/// A little-endian field of the archive.
template <class T>
T field(const std::vector<std::byte>& bytes, std::size_t at) {
  REQUIRE(at + sizeof(T) <= bytes.size());
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof(T));
  return v;
}

std::string text(const std::vector<std::byte>& bytes, std::size_t at, std::size_t n) {
  REQUIRE(at + n <= bytes.size());
  return {reinterpret_cast<const char*>(bytes.data()) + at, n};
}

std::string header_of(std::initializer_list<std::size_t> shape, const char* descr = "<f4") {
  const std::vector<std::size_t> s(shape);
  return npy_header(descr, s);
}

/// The dict of a header, without magic, length and padding.
std::string dict_of(const std::string& header) {
  const auto end = header.find('}');
  REQUIRE(end != std::string::npos);
  return header.substr(10, end + 1 - 10);
}

}  // namespace

TEST_CASE("crc32 gives the check value of CRC-32/ISO-HDLC and continues over pieces") {
  CHECK(crc32(std::string_view("123456789")) == 0xCBF43926u);
  CHECK(crc32(std::string_view("")) == 0u);
  CHECK(crc32(std::string_view("The quick brown fox jumps over the lazy dog")) == 0x414FA339u);
  CHECK(crc32(std::string_view("56789"), crc32(std::string_view("1234"))) == 0xCBF43926u);
}

TEST_CASE("the .npy header: magic, version 1.0, length, the dict numpy writes, 64-byte aligned") {
  // 128 bytes, byte for byte what numpy.save (1.24) writes for a float32 array of this shape.
  const std::string h = header_of({2, 3});
  REQUIRE(h.size() == 128);
  CHECK(h.substr(0, 6) == "\x93NUMPY");
  CHECK(h[6] == '\x01');
  CHECK(h[7] == '\x00');
  CHECK(static_cast<unsigned char>(h[8]) + 256u * static_cast<unsigned char>(h[9]) == h.size() - 10);
  CHECK(dict_of(h) == "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }");
  CHECK(h.back() == '\n');
  CHECK(h.find_first_not_of(' ', 10 + dict_of(h).size()) == h.size() - 1);  // spaces, then '\n'

  CHECK(dict_of(header_of({5})) == "{'descr': '<f4', 'fortran_order': False, 'shape': (5,), }");
  CHECK(dict_of(header_of({})) == "{'descr': '<f4', 'fortran_order': False, 'shape': (), }");
  CHECK(dict_of(header_of({4, 40, 40}, "|u1")) ==
        "{'descr': '|u1', 'fortran_order': False, 'shape': (4, 40, 40), }");
  // A long shape takes the next multiple of 64.
  const std::string big = npy_header("<f4", std::vector<std::size_t>(30, 1));
  CHECK(big.size() == 192);
  CHECK(big.back() == '\n');
  for (const auto& shape : std::vector<std::vector<std::size_t>>{{}, {7}, {123456789, 2}, {1, 1, 1, 1, 1, 1}})
    CHECK(npy_header("<f8", shape).size() % 64 == 0);
}

TEST_CASE("an archive of two arrays: local headers, stored data, central directory, end record") {
  NpzWriter w;
  const std::vector<float> weights{1.f, -2.f, 3.5f, 0.f, 1e-7f, 6.f};
  w.add("layer.0.weight", weights, {3, 2});
  w.add_text("meta.json", "{\"a\": 1}");
  CHECK(w.size() == 2);
  CHECK(w.has("meta.json"));
  CHECK_FALSE(w.has("meta.json.npy"));
  const std::vector<std::byte> zip = w.serialise();

  struct Expected {
    std::string file_name, npy;
  };
  std::string npy0 = header_of({3, 2});
  npy0.append(reinterpret_cast<const char*>(weights.data()), weights.size() * sizeof(float));
  const std::string npy1 = header_of({8}, "|u1") + "{\"a\": 1}";
  const std::array<Expected, 2> expected{{{"layer.0.weight.npy", npy0}, {"meta.json.npy", npy1}}};

  std::size_t at = 0;
  std::vector<std::uint32_t> offsets;
  for (const auto& e : expected) {
    CAPTURE(e.file_name);
    offsets.push_back(static_cast<std::uint32_t>(at));
    CHECK(field<std::uint32_t>(zip, at) == 0x04034b50u);
    CHECK(field<std::uint16_t>(zip, at + 4) == 20);  // version needed: 2.0
    CHECK(field<std::uint16_t>(zip, at + 6) == 0);   // flags
    CHECK(field<std::uint16_t>(zip, at + 8) == 0);   // stored
    CHECK(field<std::uint16_t>(zip, at + 10) == 0);  // 00:00
    CHECK(field<std::uint16_t>(zip, at + 12) == 0x21);  // 1980-01-01
    CHECK(field<std::uint32_t>(zip, at + 14) == crc32(std::string_view(e.npy)));
    CHECK(field<std::uint32_t>(zip, at + 18) == e.npy.size());
    CHECK(field<std::uint32_t>(zip, at + 22) == e.npy.size());
    CHECK(field<std::uint16_t>(zip, at + 26) == e.file_name.size());
    CHECK(field<std::uint16_t>(zip, at + 28) == 0);
    CHECK(text(zip, at + 30, e.file_name.size()) == e.file_name);
    at += 30 + e.file_name.size();
    CHECK(text(zip, at, e.npy.size()) == e.npy);
    at += e.npy.size();
  }
  const std::size_t directory = at;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto& e = expected[i];
    CAPTURE(e.file_name);
    CHECK(field<std::uint32_t>(zip, at) == 0x02014b50u);
    CHECK(field<std::uint16_t>(zip, at + 4) == 20);
    CHECK(field<std::uint16_t>(zip, at + 6) == 20);
    CHECK(field<std::uint16_t>(zip, at + 10) == 0);
    CHECK(field<std::uint32_t>(zip, at + 16) == crc32(std::string_view(e.npy)));
    CHECK(field<std::uint32_t>(zip, at + 20) == e.npy.size());
    CHECK(field<std::uint32_t>(zip, at + 24) == e.npy.size());
    CHECK(field<std::uint16_t>(zip, at + 28) == e.file_name.size());
    CHECK(field<std::uint32_t>(zip, at + 42) == offsets[i]);
    CHECK(text(zip, at + 46, e.file_name.size()) == e.file_name);
    at += 46 + e.file_name.size();
  }
  CHECK(field<std::uint32_t>(zip, at) == 0x06054b50u);
  CHECK(field<std::uint16_t>(zip, at + 8) == 2);
  CHECK(field<std::uint16_t>(zip, at + 10) == 2);
  CHECK(field<std::uint32_t>(zip, at + 12) == at - directory);
  CHECK(field<std::uint32_t>(zip, at + 16) == directory);
  CHECK(field<std::uint16_t>(zip, at + 20) == 0);
  CHECK(zip.size() == at + 22);
  // The data of each array starts 64-byte aligned within its entry.
  CHECK((npy0.size() - weights.size() * sizeof(float)) % 64 == 0);
}

TEST_CASE("the other element types and a 0-d array") {
  NpzWriter w;
  w.add("d", std::vector<double>{1.0, 2.0});
  w.add("i", std::vector<std::int32_t>{-1, 2, 3, 4}, {2, 2});
  w.add("l", std::array<std::int64_t, 1>{7}, {});
  const std::vector<std::byte> zip = w.serialise();
  const std::string all(reinterpret_cast<const char*>(zip.data()), zip.size());
  CHECK(all.find("'descr': '<f8', 'fortran_order': False, 'shape': (2,), }") != std::string::npos);
  CHECK(all.find("'descr': '<i4', 'fortran_order': False, 'shape': (2, 2), }") != std::string::npos);
  CHECK(all.find("'descr': '<i8', 'fortran_order': False, 'shape': (), }") != std::string::npos);
}

TEST_CASE("an empty archive is just the end record") {
  const std::vector<std::byte> zip = NpzWriter{}.serialise();
  REQUIRE(zip.size() == 22);
  CHECK(field<std::uint32_t>(zip, 0) == 0x06054b50u);
  CHECK(field<std::uint16_t>(zip, 10) == 0);
}

TEST_CASE("bad names, repeated names and shapes that do not hold the values are refused") {
  NpzWriter w;
  const std::vector<float> v{1.f, 2.f, 3.f};
  w.add("x", v);
  auto message = [&](auto&& add) {
    try {
      add();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  CHECK(message([&] { w.add("x", v); }) == "NpzWriter: array 'x' added twice");
  CHECK(message([&] { w.add("y", v, {2, 2}); }) ==
        "NpzWriter::add('y'): the shape (2, 2) holds 4 values, given 3");
  CHECK(message([&] { w.add("", v); }).find("array name ''") != std::string::npos);
  CHECK(message([&] { w.add("a/b", v); }).find("array name 'a/b': expected 1 to 200 characters") !=
        std::string::npos);
  CHECK(message([&] { w.add(std::string(201, 'a'), v); }).find("expected 1 to 200 characters") !=
        std::string::npos);
  CHECK(w.size() == 1);  // nothing of a refused array was kept
}

TEST_CASE("save writes the serialised bytes atomically, and the error for an unwritable path names it") {
  const grl_test::ScratchDir dir("npz");
  NpzWriter w;
  w.add("v", std::vector<float>{0.5f, 0.25f});
  w.save(dir / "a.npz");
  std::ifstream in(dir / "a.npz", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto expected = w.serialise();
  CHECK(bytes == std::string(reinterpret_cast<const char*>(expected.data()), expected.size()));

  const fs::path missing = dir / "no such dir" / "b.npz";
  try {
    w.save(missing);
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find(missing.string()) != std::string::npos);
  }
  CHECK_FALSE(fs::exists(dir / "no such dir"));
  // Only a.npz: no temporary file stays behind.
  CHECK(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()) == 1);
}
