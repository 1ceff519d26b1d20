// grl-train with graph_layer gat and sage: a short run writes every file and records the
// layer in config.json and in its checkpoint's network; --eval of that checkpoint reads the
// layer from config.json and gives the run's own test rows; a checkpoint evaluated or resumed
// as another layer is refused (exit 3) and nothing is written; self_loops with gat or sage is
// a configuration error (exit 2) naming both keys.

#include "run_program.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

using namespace grl_test;

namespace {

/// test.csv's rows without wall_seconds, the one column that may differ between two runs.
std::vector<std::string> test_rows(const fs::path& run) {
  std::vector<std::string> out;
  for (const auto& l : lines_of(slurp(run / "test.csv"))) out.push_back(l.substr(0, l.rfind(',')));
  return out;
}

/// A finished two-episode D3QN run on `layer` (one test episode) in dir/run.
fs::path layer_run(const fs::path& dir, const std::string& layer) {
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const Outcome r = run_grl_train({"--config", (dir / "config.json").string(), "--set", "graph_layer=" + layer,
                                   "--out", (dir / "run").string(), "--quiet"});
  REQUIRE_MESSAGE(r.status == 0, r.output);
  return dir / "run";
}

void check_layer(const std::string& layer, const std::string& signature_element) {
  const fs::path dir = fresh_dir("graph_layer_" + layer);
  const fs::path run = layer_run(dir, layer);
  for (const char* f : {"config.json", "meta.json", "train.csv", "test.csv", "checkpoint.grl", "done"})
    CHECK_MESSAGE(fs::exists(run / f), f);
  CHECK(lines_of(slurp(run / "train.csv")).size() == 3);  // header + 2 episodes
  CHECK(lines_of(slurp(run / "test.csv")).size() == 2);   // header + 1 episode
  const auto config = nlohmann::json::parse(slurp(run / "config.json"));
  CHECK(config.at("graph_layer") == layer);
  CHECK(config.at("architecture") == "reference");
  CHECK(slurp(run / "checkpoint.grl").find(signature_element) != std::string::npos);

  // --eval takes the layer from the run's config.json.
  const std::string ckpt = (run / "checkpoint.grl").string();
  const Outcome eval = run_grl_train({"--eval", ckpt, "--out", (dir / "eval").string(), "--quiet"});
  REQUIRE_MESSAGE(eval.status == 0, eval.output);
  CHECK(nlohmann::json::parse(slurp(dir / "eval" / "config.json")).at("graph_layer") == layer);
  CHECK(test_rows(dir / "eval") == test_rows(run));

  // The same checkpoint as a GCN network: another shape.
  const Outcome as_gcn =
      run_grl_train({"--eval", ckpt, "--out", (dir / "as_gcn").string(), "--set", "graph_layer=gcn", "--quiet"});
  CAPTURE(as_gcn.output);
  CHECK(as_gcn.status == 3);
  CHECK(as_gcn.output.find("another shape") != std::string::npos);
  CHECK(as_gcn.output.find(signature_element) != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "as_gcn" / "test.csv"));
}

}  // namespace

TEST_CASE("graph_layer gat: a run, its --eval, and its checkpoint refused as gcn") {
  check_layer("gat", "GraphAttention 32x32 heads 4 mean");
}

TEST_CASE("graph_layer sage: a run, its --eval, and its checkpoint refused as gcn") {
  check_layer("sage", "GraphSage 32x32 mean root");
}

TEST_CASE("a gcn checkpoint evaluated as gat, or resumed as sage, is refused and nothing is written") {
  const fs::path dir = fresh_dir("graph_layer_mismatch");
  const fs::path run = layer_run(dir, "gcn");
  const std::string ckpt = (run / "checkpoint.grl").string();
  const Outcome as_gat =
      run_grl_train({"--eval", ckpt, "--out", (dir / "as_gat").string(), "--set", "graph_layer=gat", "--quiet"});
  CAPTURE(as_gat.output);
  CHECK(as_gat.status == 3);
  CHECK(as_gat.output.find("another shape") != std::string::npos);
  CHECK(as_gat.output.find("GraphConv 32x32 nobias relu dense") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "as_gat" / "test.csv"));

  // --resume reads config.json; one edited to another layer no longer fits the checkpoint.
  auto config = nlohmann::json::parse(slurp(run / "config.json"));
  config["graph_layer"] = "sage";
  config["episodes"] = 3;
  write_text(run / "config.json", config.dump());
  const std::string train_before = slurp(run / "train.csv");
  const Outcome resumed = run_grl_train({"--resume", ckpt, "--quiet"});
  CAPTURE(resumed.output);
  CHECK(resumed.status == 3);
  CHECK(resumed.output.find("another shape") != std::string::npos);
  CHECK(slurp(run / "train.csv") == train_before);
}

TEST_CASE("architecture=self_loops with gat or sage exits 2 naming both keys, and writes nothing") {
  const fs::path dir = fresh_dir("graph_layer_self_loops");
  for (const std::string layer : {"gat", "sage"}) {
    CAPTURE(layer);
    const Outcome r = run_grl_train({"--set", "graph_layer=" + layer, "--set", "architecture=self_loops", "--out",
                                     (dir / layer).string(), "--quiet"});
    CAPTURE(r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find("'architecture' = \"self_loops\"") != std::string::npos);
    CHECK(r.output.find("'graph_layer' = \"" + layer + "\"") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / layer));
  }
  const Outcome bad = run_grl_train({"--set", "graph_layer=gin", "--print-config"});
  CHECK(bad.status == 2);
  CHECK(bad.output.find("'graph_layer' = \"gin\"") != std::string::npos);
  CHECK(bad.output.find("expected one of gcn, gat, sage") != std::string::npos);
}
