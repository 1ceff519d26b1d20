// grl::io metric logs: exact text of CSV and JSONL rows, flushing per row, resuming.

#include "scratch_dir.hpp"

#include <grl/io/metrics_log.hpp>

#include <doctest/doctest.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using grl::io::MetricValue;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh_dir(const std::string& name) { return grl_test::fresh_scratch_dir("metrics_log_" + name); }

}  // namespace

TEST_CASE("rows are written exactly, shortest round-trip, non-finite as empty / null") {
  const fs::path d = fresh_dir("text");
  grl::io::MetricsLog log(d, "train", {"episode", "reward", "loss"});
  log.write({MetricValue(1), 0.1, std::nan("")});
  log.write({MetricValue(std::int64_t{-2}), 1e-300, 2.5});
  log.write({MetricValue(std::uint64_t{3}), 3375.5, INFINITY});
  CHECK(log.rows() == 3);
  // Every row is on disk while the writer is still open: a crash loses nothing logged.
  CHECK(slurp(d / "train.csv") == "episode,reward,loss\n1,0.1,\n-2,1e-300,2.5\n3,3375.5,\n");
  CHECK(slurp(d / "train.jsonl") ==
        "{\"episode\":1,\"reward\":0.1,\"loss\":null}\n"
        "{\"episode\":-2,\"reward\":1e-300,\"loss\":2.5}\n"
        "{\"episode\":3,\"reward\":3375.5,\"loss\":null}\n");
}

TEST_CASE("a real is written so that it reads back to the same double") {
  const fs::path d = fresh_dir("roundtrip");
  const double values[] = {1.0 / 3.0, 16.666666666666668, 5e-324, -123456.789e10};
  {
    grl::io::CsvLog csv(d / "x.csv", {"v"});
    for (double v : values) csv.write({MetricValue(v)});
  }
  std::ifstream in(d / "x.csv");
  std::string line;
  std::getline(in, line);
  CHECK(line == "v");
  for (double v : values) {
    std::getline(in, line);
    double back = 0.0;
    std::from_chars(line.data(), line.data() + line.size(), back);  // stod rejects subnormals
    CHECK(back == v);
  }
}

TEST_CASE("resuming keeps the checkpointed rows, drops later ones and appends") {
  const fs::path d = fresh_dir("resume");
  {
    grl::io::MetricsLog log(d, "train", {"episode", "reward"});
    for (int e = 1; e <= 5; ++e) log.write({MetricValue(e), 10.0 * e});
  }
  {
    // A checkpoint after episode 3; episodes 4 and 5 were logged before the kill.
    grl::io::MetricsLog log(d, "train", {"episode", "reward"}, grl::io::Resume{3});
    CHECK(log.rows() == 3);
    log.write({MetricValue(4), 41.0});
  }
  CHECK(slurp(d / "train.csv") == "episode,reward\n1,10\n2,20\n3,30\n4,41\n");
  CHECK(slurp(d / "train.jsonl") ==
        "{\"episode\":1,\"reward\":10}\n{\"episode\":2,\"reward\":20}\n"
        "{\"episode\":3,\"reward\":30}\n{\"episode\":4,\"reward\":41}\n");
  CHECK_FALSE(fs::exists(d / "train.csv.tmp"));
}

TEST_CASE("resuming refuses a file with other columns or too few rows") {
  const fs::path d = fresh_dir("resume_bad");
  {
    grl::io::CsvLog csv(d / "a.csv", {"episode", "reward"});
    csv.write({MetricValue(1), 1.0});
  }
  CHECK_THROWS_WITH_AS(grl::io::CsvLog(d / "a.csv", {"episode", "loss"}, grl::io::Resume{1}),
                       doctest::Contains("has header 'episode,reward'; expected 'episode,loss'"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(grl::io::CsvLog(d / "a.csv", {"episode", "reward"}, grl::io::Resume{4}),
                       doctest::Contains("holds 2 lines; resuming needs at least 5"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(grl::io::CsvLog(d / "missing.csv", {"episode"}, grl::io::Resume{0}),
                       doctest::Contains("cannot reopen"), std::runtime_error);
}

TEST_CASE("rows of the wrong width and unusable column names are rejected") {
  const fs::path d = fresh_dir("bad");
  grl::io::MetricsLog log(d, "t", {"a", "b"});
  CHECK_THROWS_WITH_AS(log.write({MetricValue(1)}), doctest::Contains("a row of 1 values; expected 2"),
                       std::invalid_argument);
  CHECK(log.rows() == 0);
  CHECK_THROWS_WITH_AS(grl::io::CsvLog(d / "c.csv", {"a,b"}), doctest::Contains("'a,b'"),
                       std::invalid_argument);
  CHECK_THROWS_AS(grl::io::JsonlLog(d / "c.jsonl", {"q\"uote"}), std::invalid_argument);
  CHECK_THROWS_AS(grl::io::CsvLog(d / "c.csv", {}), std::invalid_argument);
  CHECK_THROWS_WITH_AS(grl::io::CsvLog(d / "no/such/dir/c.csv", {"a"}), doctest::Contains("cannot open"),
                       std::runtime_error);
}
