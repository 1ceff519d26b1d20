// Errors are exceptions with context, never crashes: a second simulation, missing netconvert,
// an unwritable work directory, bad values, bad actions, protocol misuse, libsumo failures.
#include "sumo_test_support.hpp"

#include <libsumo/Simulation.h>

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>

using grl_test::Env;

namespace {
template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}
bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
}  // namespace

TEST_CASE("a second simultaneous simulation is refused with a clear message") {
  {
    Env first(grl_test::sumo_config("errors_second"));
    first.reset(1);
    CHECK_THROWS_AS(Env(grl_test::sumo_config("errors_second")), std::logic_error);
    const std::string msg = message_of([] { Env second(grl_test::sumo_config("errors_second")); });
    CHECK(has(msg, "already live"));
    CHECK(has(msg, "one simulation per process"));
    // The refused one did not disturb the live one.
    const double reward = first.step(Env::actions_type::Ones()).reward;
    CHECK(reward == doctest::Approx(first.reward_terms().total));
  }
  // Once the first is gone, a new one may start.
  Env third(grl_test::sumo_config("errors_second"));
  third.reset(2);
  CHECK(third.simulation_step() == third.config().warmup_steps);
}

TEST_CASE("netconvert missing: the message names the program and the fix") {
  auto c = grl_test::sumo_config("errors_netconvert");
  std::filesystem::remove_all(c.work_dir);  // no cached network to fall back on
  c.netconvert = "grl-no-such-netconvert";
  const std::string msg = message_of([&] { Env env(c); });
  CHECK(has(msg, "grl-no-such-netconvert"));
  CHECK(has(msg, "not on PATH"));
}

TEST_CASE("netconvert failing: the message quotes its log") {
  auto c = grl_test::sumo_config("errors_netconvert_fails");
  std::filesystem::remove_all(c.work_dir);
  c.netconvert = "false";  // exits 1
  const std::string msg = message_of([&] { Env env(c); });
  CHECK(has(msg, "exited with status 1"));
  CHECK(has(msg, "netconvert.log"));
}

TEST_CASE("work directory not writable: the message names the directory") {
  const std::string base = grl_test::scratch_path("errors_workdir").string();
  std::filesystem::create_directories(base);
  std::ofstream(base + "/a_file") << "x";
  auto c = grl_test::sumo_config("errors_workdir");
  c.work_dir = base + "/a_file/sub";  // below a regular file: cannot be created
  const std::string msg = message_of([&] { Env env(c); });
  CHECK(has(msg, "cannot create work directory"));
  CHECK(has(msg, "a_file/sub"));
}

TEST_CASE("bad configuration values are named with what was expected") {
  auto c = grl_test::sumo_config("errors_config");
  c.ramp_positions = {400.0, 200.0};
  const std::string msg = message_of([&] { Env env(c); });
  CHECK(has(msg, "ramp_positions = [400, 200]"));
  CHECK(has(msg, "driving order"));
  c = grl_test::sumo_config("errors_config");
  c.horizon = 0;
  CHECK_THROWS_AS(Env{c}, std::invalid_argument);
  c = grl_test::sumo_config("errors_config");
  c.hv_inflow = -1.0;
  CHECK(has(message_of([&] { Env env(c); }), "hv_inflow"));
  // SUMO would read the path as a list of two files.
  c = grl_test::sumo_config("errors_config");
  c.work_dir += "/a,b";
  const std::string comma = message_of([&] { Env env(c); });
  CHECK(has(comma, "work_dir"));
  CHECK(has(comma, "without ','"));
  CHECK(!std::filesystem::exists(c.work_dir));
}

TEST_CASE("the libsumo back end refuses sumo-gui and names the back end that runs it") {
  const std::string msg =
      message_of([] { Env env(grl_test::sumo_config("errors_gui"), grl::sumo::SimulatorOptions{.gui = true}); });
  CHECK(has(msg, "libsumo back end cannot run sumo-gui"));
  CHECK(has(msg, "grl::sumo::Traci"));
  CHECK_THROWS_AS(Env(grl_test::sumo_config("errors_gui"), grl::sumo::SimulatorOptions{.gui = true}),
                  std::invalid_argument);
  // The refusal claimed nothing: an environment without the GUI starts as usual.
  Env env(grl_test::sumo_config("errors_gui"));
  env.reset(1);
  CHECK(env.simulation_time() == doctest::Approx(env.config().warmup_steps * env.config().step_length));
  CHECK(env.simulator_binary() == "sumo");
}

TEST_CASE("protocol misuse and bad actions throw, libsumo failures carry context") {
  Env env(grl_test::sumo_config("errors_protocol"));
  CHECK(has(message_of([&] { env.step(Env::actions_type::Ones()); }), "before reset"));
  env.reset(1);
  grl::sumo::PaperRampEnvironment::actions_type a = Env::actions_type::Ones();
  int av = -1;
  for (int t = 0; av < 0 && t < 500; ++t) {
    env.step(a);
    for (int i = Env::num_hv; i < Env::num_nodes; ++i) {
      if (env.observation().mask(i) == 1) av = i;
    }
  }
  REQUIRE(av >= 0);
  a(av) = 5;
  const std::string msg = message_of([&] { env.step(a); });
  CHECK(has(msg, "action 5"));
  CHECK(has(msg, "slot " + std::to_string(av)));
  a(av) = 1;
  a(0) = 99;  // an HV slot: ignored
  env.step(a);
  CHECK_THROWS_AS(env.finish_step(), std::logic_error);  // no advance before it

  // The simulation closed behind the environment's back: an exception naming the step.
  libsumo::Simulation::close();
  const std::string fail = message_of([&] { env.step(Env::actions_type::Ones()); });
  CHECK(has(fail, "grl::sumo"));
  CHECK(has(fail, "simulation step"));
  CHECK(env.episode_over());
  CHECK(has(message_of([&] { env.step(Env::actions_type::Ones()); }), "call reset"));
  // reset starts a fresh simulation.
  env.reset(2);
  const double reward = env.step(Env::actions_type::Ones()).reward;
  CHECK(reward == doctest::Approx(env.reward_terms().total));
}
