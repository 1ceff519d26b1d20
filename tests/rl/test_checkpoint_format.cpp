// The checkpoint container: round trip, shape mismatch naming the shape, and every kind of
// damaged file (truncated at any byte, bad magic, bad version, flipped bytes, lying lengths)
// failing with a CheckpointError that says what is wrong.

#include "scratch_dir.hpp"

#include <grl/io/checkpoint.hpp>

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using grl::io::CheckpointError;
using grl::io::CheckpointReader;
using grl::io::CheckpointWriter;

namespace {

const std::string signature = "GraphQNetwork<N=40,F=8,A=3>[Dense 8x32 bias relu|Dense 32x32 bias relu]";

std::vector<std::byte> sample_file() {
  CheckpointWriter w(signature);
  const std::array<float, 5> weights{1.f, -2.f, 3.5f, 0.f, 1e-7f};
  w.section("weights").put_span(std::span<const float>(weights));
  auto& counters = w.section("counters");
  counters.put<std::int64_t>(1234);
  counters.put<std::uint8_t>(7);
  w.section("empty");
  return w.serialise();
}

CheckpointReader parse(std::vector<std::byte> bytes) {
  return CheckpointReader(std::move(bytes), "test");
}

/// In this process's scratch directory: test cases running at once never share a file.
fs::path temp_path(const char* name) { return grl_test::scratch_path(name); }

/// A payload with a correct checksum (so parsing reaches the lengths) built by hand.
std::vector<std::byte> with_payload(const grl::io::ByteWriter& payload) {
  grl::io::ByteWriter out;
  out.append(grl::io::checkpoint_magic, 8);
  out.put<std::uint32_t>(grl::io::checkpoint_format_version);
  out.put<std::uint32_t>(0);
  out.put<std::uint64_t>(payload.size());
  out.put<std::uint64_t>(grl::io::fnv1a64(payload.bytes()));
  out.append(payload.bytes().data(), payload.size());
  return std::move(out.buffer());
}

}  // namespace

TEST_CASE("FNV-1a 64 matches the published test vectors") {
  auto h = [](std::string_view s) {
    return grl::io::fnv1a64(std::as_bytes(std::span<const char>(s.data(), s.size())));
  };
  CHECK(h("") == 0xcbf29ce484222325ULL);
  CHECK(h("a") == 0xaf63dc4c8601ec8cULL);
  CHECK(h("foobar") == 0x85944171f73967e8ULL);
}

TEST_CASE("round trip through a file: signature and sections come back exactly") {
  const auto path = temp_path("grl_test_ckpt_roundtrip.ckpt");
  CheckpointWriter w(signature);
  const std::array<double, 3> v{0.1, -0.2, 1e300};
  w.section("values").put_span(std::span<const double>(v));
  w.save(path);
  CHECK_FALSE(fs::exists(fs::path(path.string() + ".tmp")));  // the temp file was renamed
  w.save(path);  // overwriting an existing checkpoint works too
  const auto r = CheckpointReader::from_file(path);
  CHECK(r.shape_signature() == signature);
  CHECK_NOTHROW(r.require_shape(signature));
  std::array<double, 3> back{};
  r.read_exact("values", std::span<double>(back));
  CHECK(back == v);
  CHECK(r.has("values"));
  CHECK_FALSE(r.has("other"));
  fs::remove(path);
}

TEST_CASE("sections: values, empty sections, missing and wrongly sized ones") {
  const auto r = parse(sample_file());
  std::array<float, 5> w{};
  r.read_exact("weights", std::span<float>(w));
  CHECK(w[2] == 3.5f);
  auto c = r.section("counters");
  CHECK(c.get<std::int64_t>("steps") == 1234);
  CHECK(c.get<std::uint8_t>("flag") == 7);
  CHECK_THROWS_WITH_AS(c.get<std::uint8_t>("beyond"), doctest::Contains("truncated while reading beyond"),
                       CheckpointError);
  CHECK(r.section("empty").remaining() == 0);
  CHECK_THROWS_WITH_AS(r.section("optimizer"), doctest::Contains("no section 'optimizer'"), CheckpointError);
  std::array<float, 4> small{};
  CHECK_THROWS_WITH_AS(r.read_exact("weights", std::span<float>(small)),
                       doctest::Contains("has 20 bytes, expected 16"), CheckpointError);
}

TEST_CASE("another network's shapes: the error names the first shape that differs") {
  const auto r = parse(sample_file());
  CHECK_THROWS_WITH_AS(
      r.require_shape("GraphQNetwork<N=20,F=8,A=3>[Dense 8x32 bias relu|Dense 32x32 bias relu]"),
      doctest::Contains("'N=40' in the file, 'N=20' in this network"), CheckpointError);
  CHECK_THROWS_WITH_AS(
      r.require_shape("GraphQNetwork<N=40,F=8,A=3>[Dense 8x64 bias relu|Dense 64x32 bias relu]"),
      doctest::Contains("'Dense 8x32 bias relu' in the file, 'Dense 8x64 bias relu' in this network"),
      CheckpointError);
  CHECK_THROWS_WITH_AS(
      r.require_shape("GraphQNetwork<N=40,F=8,A=3>[Dense 8x32 bias relu|Dense 32x32 bias relu|Dueling 32x1+32x3]"),
      doctest::Contains("this network has an extra element"), CheckpointError);
}

TEST_CASE("a file cut at any byte fails with a clear error") {
  const auto full = sample_file();
  for (std::size_t n = 0; n < full.size(); ++n) {
    INFO("cut at " << n << " of " << full.size());
    std::vector<std::byte> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    CHECK_THROWS_WITH_AS(parse(std::move(cut)), doctest::Contains("truncated"), CheckpointError);
  }
}

TEST_CASE("bad magic, bad version, trailing bytes") {
  auto bytes = sample_file();
  bytes[0] = std::byte{'X'};
  CHECK_THROWS_WITH_AS(parse(bytes), doctest::Contains("bad magic"), CheckpointError);
  bytes = sample_file();
  bytes[8] = std::byte{9};
  CHECK_THROWS_WITH_AS(parse(bytes), doctest::Contains("format version 9, this build reads version 1"),
                       CheckpointError);
  bytes = sample_file();
  bytes.push_back(std::byte{0});
  CHECK_THROWS_WITH_AS(parse(bytes), doctest::Contains("trailing bytes"), CheckpointError);
}

TEST_CASE("any flipped payload byte is caught by the checksum") {
  const auto full = sample_file();
  for (std::size_t i = grl::io::checkpoint_header_size; i < full.size(); ++i) {
    INFO("byte " << i);
    auto bytes = full;
    bytes[i] ^= std::byte{0x10};
    CHECK_THROWS_WITH_AS(parse(std::move(bytes)), doctest::Contains("checksum mismatch"), CheckpointError);
  }
  auto bytes = full;
  bytes[24] ^= std::byte{1};  // the stored checksum itself
  CHECK_THROWS_AS(parse(std::move(bytes)), CheckpointError);
}

TEST_CASE("lengths that lie (with a valid checksum) fail before anything is allocated") {
  SUBCASE("huge signature length") {
    grl::io::ByteWriter p;
    p.put<std::uint64_t>(std::uint64_t{1} << 62);
    CHECK_THROWS_WITH_AS(parse(with_payload(p)), doctest::Contains("shape signature has length"),
                         CheckpointError);
  }
  SUBCASE("huge section count") {
    grl::io::ByteWriter p;
    p.put_string("sig");
    p.put<std::uint64_t>(std::uint64_t{1} << 60);
    CHECK_THROWS_WITH_AS(parse(with_payload(p)), doctest::Contains("cannot fit"), CheckpointError);
  }
  SUBCASE("huge section length") {
    grl::io::ByteWriter p;
    p.put_string("sig");
    p.put<std::uint64_t>(1);
    p.put_string("weights");
    p.put<std::uint64_t>(~std::uint64_t{0});
    p.put<std::uint64_t>(0);
    CHECK_THROWS_WITH_AS(parse(with_payload(p)), doctest::Contains("truncated while reading section 'weights'"),
                         CheckpointError);
  }
  SUBCASE("bytes after the last section") {
    grl::io::ByteWriter p;
    p.put_string("sig");
    p.put<std::uint64_t>(0);
    p.put<std::uint32_t>(5);
    CHECK_THROWS_WITH_AS(parse(with_payload(p)), doctest::Contains("unparsed bytes"), CheckpointError);
  }
}

TEST_CASE("a missing file and bad section names are reported with the path or name") {
  CHECK_THROWS_WITH_AS(CheckpointReader::from_file("/nonexistent/dir/x.ckpt"),
                       doctest::Contains("/nonexistent/dir/x.ckpt"), CheckpointError);
  CheckpointWriter w("sig");
  w.section("a");
  CHECK_THROWS_WITH_AS(w.section("a"), doctest::Contains("'a' written twice"), std::invalid_argument);
  CHECK_THROWS_AS(w.section(""), std::invalid_argument);
  CHECK_THROWS_AS(w.save("/nonexistent/dir/x.ckpt"), std::runtime_error);
}
