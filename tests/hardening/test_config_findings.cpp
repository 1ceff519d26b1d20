// The config fuzzer's findings in apps/grl-train/config.hpp (docs/reliability.md), as
// grl-train sees them: each must exit 2 with a message naming the problem, never crash.
// The 2^63 case was undefined behaviour that only clang's UBSan reports (gcc's
// -fsanitize=undefined leaves out float-cast-overflow): its reproducer is also in the fuzz
// corpus, which fuzz_config replays under clang.

#include "run_program.hpp"

#include <doctest/doctest.h>

#include <string>

namespace {

using namespace grl_test;

Outcome run_with(const std::string& name, const std::string& text) {
  const fs::path dir = fresh_dir(name);
  write_text(dir / "config.json", text);
  return run_grl_train({"--config", (dir / "config.json").string(), "--out", (dir / "run").string(),
                        "--quiet"});
}

}  // namespace

TEST_CASE("a number beyond double range exits 2, naming the document") {
  const Outcome r = run_with("finding_overflow", R"({"gamma": 1e400})");
  CHECK_MESSAGE(r.status == 2, r.output);
  CHECK(r.output.find("1e400") != std::string::npos);
}

TEST_CASE("an integer key given 2^63 as a float exits 2 with the key and range") {
  const Outcome r = run_with("finding_cast", R"({"seed": 9223372036854775808.0})");
  CHECK_MESSAGE(r.status == 2, r.output);
  CHECK(r.output.find("'seed'") != std::string::npos);
}

TEST_CASE("deeply nested JSON exits 2 before anything recursive touches it") {
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  const Outcome top = run_with("finding_deep_top", deep);
  CHECK_MESSAGE(top.status == 2, top.output.substr(0, 300));
  const Outcome value = run_with("finding_deep_value", R"({"gamma": )" + deep + "}");
  CHECK_MESSAGE(value.status == 2, value.output.substr(0, 300));
}
