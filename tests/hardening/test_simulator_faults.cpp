// The adapter facing a scenario that breaks its assumptions mid-episode: more AVs than slots
// and a vehicle of an unknown flow. Each must end the step with an exception naming the
// vehicle and what was expected, never a crash or a silently dropped vehicle.

#include "scratch_dir.hpp"
#include "tamper_routes.hpp"

#include <grl/sumo.hpp>

#include <doctest/doctest.h>

#include <fstream>
#include <sstream>
#include <string>

namespace {

using Env = grl::sumo::PaperRampEnvironment;

grl::sumo::RampScenarioConfig config(const std::string& name) {
  auto c = grl::sumo::paper_preset();
  c.work_dir = grl_test::scratch_path(name).string();
  c.warmup_steps = 20;
  return c;
}

/// Resets, then steps with "straight" until an exception; its message, or "" after `limit` steps.
std::string first_error(Env& env, int limit) {
  try {
    env.reset(1);  // the warm-up may meet the fault already
    for (int t = 0; t < limit; ++t) {
      if (env.step(Env::actions_type::Ones()).done) return "(episode ended)";
    }
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("more AVs than slots: the step fails naming the vehicle and the full slots") {
  Env env(config("too_many_avs"));
  grl_test::set_flow(env.files().routes, "av_0", 30);  // 30 + 10 AVs for 20 slots
  const std::string msg = first_error(env, 1000);
  CAPTURE(msg);
  CHECK(msg.find("vehicle 'av_0.") != std::string::npos);
  CHECK(msg.find("all 20 AV slots are taken") != std::string::npos);
  CHECK(env.episode_over());  // the episode cannot go on; reset() is the way out
}

TEST_CASE("a vehicle of an unknown flow: the step fails naming it and the known flows") {
  Env env(config("unknown_flow"));
  {
    // A copy of the HV flow under another id.
    std::ifstream in(env.files().routes);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const auto at = text.find("<flow id=\"hv\"");
    REQUIRE(at != std::string::npos);
    std::string line = text.substr(at, text.find("/>", at) + 2 - at);
    line.replace(0, 13, "<flow id=\"truck\"");
    text.insert(at, line + "\n  ");
    std::ofstream(env.files().routes) << text;
  }
  const std::string msg = first_error(env, 1000);
  CAPTURE(msg);
  CHECK(msg.find("vehicle 'truck.") != std::string::npos);
  CHECK(msg.find("expected only the flows hv, av_0 and av_1") != std::string::npos);
}
