// grl-train under faults from its surroundings: a wrong SUMO_HOME, sumo and netconvert
// missing from PATH, SIGKILL in the middle of training followed by --resume, and a
// simulator failure in the middle of a run.

#include "run_program.hpp"
#include "spawn_grl_train.hpp"
#include "tamper_routes.hpp"

#include <doctest/doctest.h>

#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <optional>
#include <string>
#include <vector>

namespace {

using namespace grl_test;

/// Sets an environment variable for its lifetime, restoring the previous value.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = ::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

/// One short training episode and one test episode.
std::string tiny_run_config(const fs::path& work_dir) {
  std::string c = small_config(work_dir);
  c.replace(c.find("\"episodes\": 2"), 13, "\"episodes\": 1");
  return c;
}

/// Runs 8 episodes (a checkpoint after each), sends `sig` once two are logged, resumes, and
/// checks the rows against an uninterrupted run. SIGINT/SIGTERM are handled (the episode
/// ends, a final checkpoint, exit 128 + signal); SIGKILL is not: the last checkpoint is all.
void interrupt_and_resume(const std::string& name, int sig) {
  const fs::path dir = fresh_dir(name);
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const std::vector<std::string> common{"--algo", "d3qn", "--episodes", "8", "--test-episodes", "1",
                                        "--checkpoint-every", "1", "--quiet"};
  std::vector<std::string> whole_args{"--config", (dir / "config.json").string(), "--out",
                                      (dir / "whole").string()};
  whole_args.insert(whole_args.end(), common.begin(), common.end());
  const Outcome whole = run_grl_train(whole_args);
  REQUIRE_MESSAGE(whole.status == 0, whole.output);

  const fs::path part = dir / "part";
  std::vector<std::string> args{GRL_TRAIN_EXE, "--config", (dir / "config.json").string(), "--out",
                                part.string()};
  args.insert(args.end(), common.begin(), common.end());
  const pid_t pid = spawn_grl_train(args, dir / "part.log");
  // Two episodes logged: a checkpoint exists and the signal lands in episode 3 (or in the
  // checkpoint write after episode 2: the rename keeps the previous file whole).
  wait_for_rows(part / "train.csv", 2);
  REQUIRE(::kill(pid, sig) == 0);
  int raw = 0;
  REQUIRE(::waitpid(pid, &raw, 0) == pid);
  if (WIFEXITED(raw) && WEXITSTATUS(raw) == 0) {
    MESSAGE("grl-train finished before the signal arrived; nothing to resume");
  } else {
    if (sig == SIGKILL) {
      REQUIRE(WIFSIGNALED(raw));
      CHECK(WTERMSIG(raw) == SIGKILL);
    } else {
      REQUIRE(WIFEXITED(raw));
      CHECK(WEXITSTATUS(raw) == 128 + sig);
    }
    CHECK_FALSE(fs::exists(part / "done"));
    REQUIRE(fs::exists(part / "checkpoint.grl"));
    const Outcome resumed = run_grl_train({"--resume", (part / "checkpoint.grl").string(), "--quiet"});
    REQUIRE_MESSAGE(resumed.status == 0, resumed.output);
  }
  CHECK(fs::exists(part / "done"));
  for (const char* stem : {"train.csv", "test.csv"}) {
    CAPTURE(stem);
    const auto a = rows_without_wall(dir / "whole" / stem), b = rows_without_wall(part / stem);
    CHECK(a.size() > 1);
    CHECK(a == b);
  }
}

}  // namespace

TEST_CASE("a wrong SUMO_HOME does not matter: the run completes (schemas are never fetched)") {
  const fs::path dir = fresh_dir("sumo_home");
  write_text(dir / "config.json", tiny_run_config(dir / "sumo"));  // fresh: netconvert runs too
  const ScopedEnv env("SUMO_HOME", "/nonexistent/sumo-home");
  const Outcome r = run_grl_train({"--config", (dir / "config.json").string(), "--out",
                                   (dir / "run").string(), "--quiet"});
  CHECK_MESSAGE(r.status == 0, r.output);
  CHECK(fs::exists(dir / "run" / "done"));
  CHECK(lines_of(slurp(dir / "run" / "train.csv")).size() == 2);
}

TEST_CASE("no SUMO_HOME at all: the run completes and nothing warns about it") {
  const fs::path dir = fresh_dir("no_sumo_home");
  write_text(dir / "config.json", tiny_run_config(dir / "sumo"));
  const char* old = ::getenv("SUMO_HOME");
  const std::optional<std::string> saved = old ? std::optional<std::string>(old) : std::nullopt;
  ::unsetenv("SUMO_HOME");
  const Outcome r = run_grl_train({"--config", (dir / "config.json").string(), "--out",
                                   (dir / "run").string(), "--quiet"});
  if (saved) ::setenv("SUMO_HOME", saved->c_str(), 1);
  CHECK_MESSAGE(r.status == 0, r.output);
  CHECK(r.output.find("SUMO_HOME") == std::string::npos);
  CHECK(fs::exists(dir / "run" / "done"));
}

TEST_CASE("no sumo or netconvert on PATH: a cached network runs, a fresh one exits 1 naming netconvert") {
  const fs::path dir = fresh_dir("no_path");
  const fs::path empty_bin = dir / "bin";
  fs::create_directories(empty_bin);
  write_text(dir / "config.json", tiny_run_config(dir / "sumo"));
  {
    // libsumo is linked in: the `sumo` program is never needed, netconvert only on a cache miss.
    const Outcome first = run_grl_train({"--config", (dir / "config.json").string(), "--out",
                                         (dir / "cached0").string(), "--quiet"});
    REQUIRE_MESSAGE(first.status == 0, first.output);
    const ScopedEnv path("PATH", empty_bin.string());
    const Outcome cached = run_grl_train({"--config", (dir / "config.json").string(), "--out",
                                          (dir / "cached").string(), "--quiet"});
    CHECK_MESSAGE(cached.status == 0, cached.output);
    CHECK(fs::exists(dir / "cached" / "done"));
  }
  write_text(dir / "config.json", tiny_run_config(dir / "fresh_sumo"));
  const ScopedEnv path("PATH", empty_bin.string());
  const Outcome r = run_grl_train({"--config", (dir / "config.json").string(), "--out",
                                   (dir / "fresh").string(), "--quiet"});
  CHECK(r.status == 1);
  CHECK(r.output.find("cannot run 'netconvert'") != std::string::npos);
  CHECK(r.output.find("not on PATH") != std::string::npos);
  // What was written before the simulator was needed stays, and says which run failed.
  CHECK(fs::exists(dir / "fresh" / "config.json"));
  CHECK(fs::exists(dir / "fresh" / "meta.json"));
  CHECK_FALSE(fs::exists(dir / "fresh" / "done"));
}

TEST_CASE("SIGKILL during training: --resume continues from the last checkpoint to the uninterrupted rows") {
  interrupt_and_resume("sigkill", SIGKILL);
}

TEST_CASE("SIGINT during training: exit 130 after a final checkpoint, --resume gives the uninterrupted rows") {
  interrupt_and_resume("sigint", SIGINT);
}

TEST_CASE("a simulator failure mid-run: exit 1 with the adapter's message, logged episodes and checkpoint stay") {
  const fs::path dir = fresh_dir("sim_fault");
  write_text(dir / "config.json", small_config(dir / "sumo"));
  const fs::path out = dir / "run";
  const pid_t pid = spawn_grl_train({GRL_TRAIN_EXE, "--config", (dir / "config.json").string(), "--out",
                                     out.string(), "--episodes", "8", "--checkpoint-every", "1", "--quiet"},
                                    dir / "run.log");
  wait_for_rows(out / "train.csv", 1);
  // Every episode reloads the scenario files: from the next reset on, 40 AVs come for 20 slots.
  fs::path routes;
  for (const auto& e : fs::recursive_directory_iterator(dir / "sumo"))
    if (e.path().filename() == "ramp.rou.xml") routes = e.path();
  REQUIRE(!routes.empty());
  set_flow(routes, "av_0", 30);
  int raw = 0;
  REQUIRE(::waitpid(pid, &raw, 0) == pid);
  const std::string log = slurp(dir / "run.log");
  CAPTURE(log);
  REQUIRE(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 1);
  CHECK(log.find("slots are taken") != std::string::npos);
  const auto rows = lines_of(slurp(out / "train.csv")).size() - 1;
  CHECK(rows >= 1);
  CHECK(rows < 8);
  CHECK(fs::exists(out / "checkpoint.grl"));
  CHECK_FALSE(fs::exists(out / "done"));
}
