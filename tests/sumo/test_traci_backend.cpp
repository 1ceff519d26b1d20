// The TraCI back end (a sumo child process) against libsumo (in this process): the same
// scripted episodes must give bit-identical observations, rewards, commands and metrics; and
// the back end chosen at run time (Switched) must give them on either API's table.
#include "backend_episode.hpp"
#include "scratch_dir.hpp"

#include <grl/sumo/switched_backend.hpp>

#include <doctest/doctest.h>

#include <cstddef>
#include <stdexcept>
#include <string>

using grl::sumo::ControlMode;

namespace {

grl::sumo::RampScenarioConfig config_for(const std::string& name, ControlMode mode) {
  grl::sumo::RampScenarioConfig c = grl::sumo::paper_preset();
  c.work_dir = grl_test::scratch_path(name).string();
  c.mode = mode;
  return c;
}

void require_identical(const grl_test::EpisodeRecord& a, const grl_test::EpisodeRecord& b) {
  REQUIRE(a.steps.size() == b.steps.size());
  CHECK(a.road_length == b.road_length);
  for (std::size_t t = 0; t < a.steps.size(); ++t) {
    CAPTURE(t);
    const auto& x = a.steps[t];
    const auto& y = b.steps[t];
    REQUIRE(x.time == y.time);
    REQUIRE(x.features == y.features);
    REQUIRE(x.adjacency == y.adjacency);
    REQUIRE(x.mask == y.mask);
    REQUIRE(x.commands == y.commands);
    REQUIRE(x.agent_rewards == y.agent_rewards);
    REQUIRE(x.reward == y.reward);
    REQUIRE(x.done == y.done);
    REQUIRE(x.truncated == y.truncated);
  }
  const auto& m = a.metrics;
  const auto& n = b.metrics;
  CHECK(m.steps == n.steps);
  CHECK(m.departed_hv == n.departed_hv);
  CHECK(m.departed_av == n.departed_av);
  CHECK(m.own_ramp_exits == n.own_ramp_exits);
  CHECK(m.wrong_ramp_exits == n.wrong_ramp_exits);
  CHECK(m.highway_end_exits == n.highway_end_exits);
  CHECK(m.collisions == n.collisions);
  CHECK(m.total_reward == n.total_reward);
  CHECK(m.av_speed_sum == n.av_speed_sum);
  CHECK(m.commands_blocked == n.commands_blocked);
  for (int k = 0; k < 3; ++k) CHECK(m.actions_requested[k] == n.actions_requested[k]);
}

void compare(const std::string& name, ControlMode mode, std::uint64_t seed) {
  const auto config = config_for(name, mode);
  const auto in_process = grl_test::libsumo_episode(config, seed, 11);
  const auto over_traci = grl_test::traci_episode(config, seed, 11);
  CHECK(in_process.binary == "sumo");
  CHECK(over_traci.binary == "sumo");
  // The episode did something worth comparing: AVs came and went, lane changes were sent.
  CHECK(in_process.metrics.departed_av > 0);
  CHECK(in_process.metrics.own_ramp_exits + in_process.metrics.wrong_exits() > 0);
  require_identical(in_process, over_traci);
}

}  // namespace

TEST_CASE("TraCI and libsumo give the same rl_safe episode (random actions, the safety filter)") {
  compare("traci_rl_safe", ControlMode::rl_safe, 5);
}

TEST_CASE("TraCI and libsumo give the same rl episode (random actions, the reference router)") {
  compare("traci_rl", ControlMode::rl, 6);
}

TEST_CASE("TraCI and libsumo give the same rule-based episode (SUMO steers the AVs)") {
  compare("traci_rule", ControlMode::rule_based, 7);
}

TEST_CASE("Switched on the libsumo table gives libsumo's rl episode") {
  const auto config = config_for("switched_libsumo", ControlMode::rl);
  grl::sumo::Switched::provide(grl_test::libsumo_calls(), &grl_test::traci_calls());
  const auto switched = grl_test::switched_episode(config, 6, 11);
  CHECK(grl::sumo::Switched::name == "libsumo");
  const auto in_process = grl_test::libsumo_episode(config, 6, 11);
  CHECK(in_process.metrics.departed_av > 0);
  require_identical(in_process, switched);
}

TEST_CASE("Switched on the TraCI table gives libsumo's rl_safe episode") {
  const auto config = config_for("switched_traci", ControlMode::rl_safe);
  // The TraCI table as the in-process choice: plain sumo as a child, no display needed.
  grl::sumo::Switched::provide(grl_test::traci_calls());
  const auto switched = grl_test::switched_episode(config, 5, 11);
  CHECK(grl::sumo::Switched::name == "TraCI");
  CHECK(switched.binary == "sumo");
  const auto in_process = grl_test::libsumo_episode(config, 5, 11);
  CHECK(in_process.metrics.own_ramp_exits + in_process.metrics.wrong_exits() > 0);
  require_identical(in_process, switched);
}

TEST_CASE("Switched refuses an environment before any table is provided, and sumo-gui without a GUI table") {
  const auto config = config_for("switched_refusals", ControlMode::rl);
  grl::sumo::Switched::clear();
  CHECK_THROWS_WITH_AS(grl_test::switched_episode(config, 1, 1), doctest::Contains("Switched::provide"), std::logic_error);
  grl::sumo::Switched::provide(grl_test::libsumo_calls());
  CHECK_THROWS_WITH_AS(grl_test::switched_episode(config, 1, 1, true), doctest::Contains("no GUI back end was provided"),
                       std::invalid_argument);
  // Neither refusal left a session behind: the next environment starts.
  const auto episode = grl_test::switched_episode(config, 1, 1);
  CHECK(episode.metrics.departed_av > 0);
}
