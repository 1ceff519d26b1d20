// grl-train --eval --gui: sumo-gui through TraCI under a virtual X server (xvfb-run) gives the
// same test rows as the libsumo evaluation (on the ramp and on the merge) and takes the
// snapshot its settings file asks for; without a display or without sumo-gui it exits 2 before writing anything.

#include "run_program.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#ifndef GRL_XVFB_RUN
#error "GRL_XVFB_RUN must name xvfb-run"
#endif

using namespace grl_test;

namespace {

/// A trained D3QN run (2 training episodes) whose checkpoint the tests evaluate.
fs::path trained_run(const fs::path& dir) {
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const Outcome r = run_grl_train({"--config", (dir / "config.json").string(), "--out", (dir / "run").string(),
                                   "--quiet"});
  REQUIRE_MESSAGE(r.status == 0, r.output);
  return dir / "run";
}

}  // namespace

TEST_CASE("--eval --gui in sumo-gui gives the libsumo evaluation's rows and the requested snapshot") {
  const fs::path dir = fresh_dir("gui_eval");
  const fs::path run = trained_run(dir);
  const std::string ckpt = (run / "checkpoint.grl").string();
  // sumo-gui's own settings: a snapshot 10 s into the simulation (the warm-up ends at 2 s).
  const fs::path shot = dir / "snapshot.png";
  write_text(dir / "view.xml", "<viewsettings>\n  <delay value=\"0\"/>\n  <snapshot file=\"" + shot.string() +
                                   "\" time=\"10\"/>\n</viewsettings>\n");
  const Outcome gui = run_program(
      GRL_XVFB_RUN, {"-a", "-s", "-screen 0 1024x400x24", GRL_TRAIN_EXE, "--eval", ckpt, "--out",
                     (dir / "gui").string(), "--episodes", "2", "--gui", "--quiet", "--set",
                     "scenario.sumo_options=[\"--gui-settings-file\", \"" + (dir / "view.xml").string() + "\"]"});
  REQUIRE_MESSAGE(gui.status == 0, gui.output);
  const Outcome plain = run_grl_train({"--eval", ckpt, "--out", (dir / "plain").string(), "--episodes", "2", "--quiet"});
  REQUIRE_MESSAGE(plain.status == 0, plain.output);
  const auto rows = rows_without_wall(dir / "gui" / "test.csv");
  CHECK(rows.size() == 3);  // header + 2 episodes
  CHECK(rows == rows_without_wall(dir / "plain" / "test.csv"));
  const std::string png = slurp(shot);
  REQUIRE(png.size() > 8);
  CHECK(png.substr(1, 3) == "PNG");
  const auto meta = nlohmann::json::parse(slurp(dir / "gui" / "meta.json"));
  CHECK(meta.at("simulator") == "sumo-gui");
  CHECK(meta.at("evaluates") == fs::absolute(ckpt).string());
}

TEST_CASE("--eval --gui of the merge's random baseline gives the libsumo evaluation's rows") {
  const fs::path dir = fresh_dir("gui_merge");
  const std::vector<std::string> args{"--scenario", "merge", "--algo", "random", "--eval", "--episodes", "1",
                                      "--set", "scenario.horizon=300", "--quiet", "--out"};
  std::vector<std::string> gui_args{"-a", "-s", "-screen 0 1024x400x24", GRL_TRAIN_EXE, "--gui"};
  gui_args.insert(gui_args.end(), args.begin(), args.end());
  gui_args.push_back((dir / "gui").string());
  const Outcome gui = run_program(GRL_XVFB_RUN, gui_args);
  REQUIRE_MESSAGE(gui.status == 0, gui.output);
  std::vector<std::string> plain_args = args;
  plain_args.push_back((dir / "plain").string());
  const Outcome plain = run_grl_train(plain_args);
  REQUIRE_MESSAGE(plain.status == 0, plain.output);
  const auto rows = rows_without_wall(dir / "gui" / "test.csv");
  REQUIRE(rows.size() == 2);  // header + 1 episode
  CHECK(rows[0].find("merge_success") != std::string::npos);
  CHECK(rows == rows_without_wall(dir / "plain" / "test.csv"));
}

TEST_CASE("--gui without a display, without sumo-gui or without --eval exits 2 and writes nothing") {
  const fs::path dir = fresh_dir("gui_errors");
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const std::string config = (dir / "config.json").string();
  const Outcome no_display = grl_train_with_env(
      {"-u", "DISPLAY"}, {"--config", config, "--algo", "rule", "--eval", "--out", (dir / "a").string(), "--gui"});
  CHECK(no_display.status == 2);
  CHECK(no_display.output.find("DISPLAY is not set") != std::string::npos);
  CHECK(no_display.output.find("xvfb-run") != std::string::npos);
  const Outcome no_program =
      grl_train_with_env({"DISPLAY=:0", "PATH=" + (dir / "empty").string()},
                         {"--config", config, "--algo", "rule", "--eval", "--out", (dir / "b").string(), "--gui"});
  CHECK(no_program.status == 2);
  CHECK(no_program.output.find("sumo-gui, which is not on PATH") != std::string::npos);
  const Outcome training = run_grl_train({"--config", config, "--out", (dir / "c").string(), "--gui"});
  CHECK(training.status == 2);
  CHECK(training.output.find("--gui goes with --eval") != std::string::npos);
  for (const char* d : {"a", "b", "c"}) {
    CAPTURE(d);
    CHECK_FALSE(fs::exists(dir / d));
  }
}
