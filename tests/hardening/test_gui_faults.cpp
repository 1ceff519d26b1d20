// --eval --gui with a sumo-gui that cannot serve: a stand-in on PATH that exits at once (as
// sumo-gui does on a display it cannot open) and one that never answers. Either way grl-train
// fails within seconds with exit 1, a message naming the display and the binary, and no
// sumo-gui left running.

#include "run_program.hpp"

#include <doctest/doctest.h>

#include <signal.h>
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

using namespace grl_test;

namespace {

/// Writes an executable sumo-gui script into `bin`.
void stand_in(const fs::path& bin, const std::string& body) {
  fs::create_directories(bin);
  write_text(bin / "sumo-gui", "#!/bin/sh\n" + body);
  ::chmod((bin / "sumo-gui").c_str(), 0755);
}

bool process_gone(pid_t pid) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < deadline) {
    if (::kill(pid, 0) != 0 && errno == ESRCH) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

Outcome gui_eval(const fs::path& dir, const fs::path& bin, const std::string& out) {
  write_text(dir / "config.json", small_config(dir / "sumo"));
  return grl_train_with_env({"DISPLAY=:99", "PATH=" + bin.string() + ":/usr/bin:/bin"},
                            {"--config", (dir / "config.json").string(), "--algo", "rule", "--eval", "--episodes",
                             "1", "--out", (dir / out).string(), "--gui", "--quiet"});
}

}  // namespace

TEST_CASE("a sumo-gui that exits at once: exit 1 within seconds naming the display, the binary and its output") {
  const fs::path dir = fresh_dir("gui_exits");
  stand_in(dir / "bin", "echo \"FXApp::openDisplay: unable to open display :99\" >&2\nexit 1\n");
  const auto t0 = std::chrono::steady_clock::now();
  const Outcome r = gui_eval(dir, dir / "bin", "eval");
  const auto seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CAPTURE(r.output);
  CHECK(r.status == 1);
  CHECK(seconds < 30);
  CHECK(r.output.find("sumo-gui exited with status 1") != std::string::npos);
  CHECK(r.output.find("DISPLAY ':99'") != std::string::npos);
  CHECK(r.output.find("unable to open display") != std::string::npos);
  CHECK(r.output.find("Retrying") == std::string::npos);
}

TEST_CASE("a sumo-gui that never answers: exit 1 after the connection timeout, the child stopped") {
  const fs::path dir = fresh_dir("gui_hangs");
  const fs::path pid_file = dir / "gui.pid";
  stand_in(dir / "bin", "echo $$ > '" + pid_file.string() + "'\nexec sleep 600\n");
  const Outcome r = gui_eval(dir, dir / "bin", "eval");
  CAPTURE(r.output);
  CHECK(r.status == 1);
  CHECK(r.output.find("did not accept a TraCI connection") != std::string::npos);
  CHECK(r.output.find("DISPLAY ':99'") != std::string::npos);
  CHECK(r.output.find("it was stopped") != std::string::npos);
  const std::string pid = slurp(pid_file);
  REQUIRE_FALSE(pid.empty());
  CHECK(process_gone(static_cast<pid_t>(std::stol(pid))));
}
