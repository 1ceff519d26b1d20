// Merge episodes with real SUMO: the built network, episodes of each density under the rule
// baseline, a passive and a random policy, tensors against libsumo's getters, speed commands,
// a bad action, determinism.
#include "merge_test_support.hpp"

#include <grl/sumo/merge/libsumo.hpp>

#include <libsumo/Edge.h>
#include <libsumo/Lane.h>
#include <libsumo/Vehicle.h>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

using grl::sumo::ControlMode;
using grl::sumo::MergeDensity;
using grl::sumo::MergeScenarioConfig;
using grl::sumo::MergeSpeedHold;
using MergeEnv = grl::sumo::DefaultMergeEnvironment;

namespace {

constexpr MergeDensity densities[] = {MergeDensity::easy, MergeDensity::medium, MergeDensity::hard};

/// The X the scenario defines for a vehicle, from libsumo's getters and lane lengths alone.
double expected_x(const MergeEnv& env, const std::string& id) {
  const std::string lane = libsumo::Vehicle::getLaneID(id);
  const double pos = libsumo::Vehicle::getLanePosition(id);
  const auto& g = env.geometry();
  if (lane.rfind("in_", 0) == 0) return pos;
  if (lane.rfind("acc_", 0) == 0) return g.acc_start + pos;
  if (lane.rfind("out_", 0) == 0) return g.out_start + pos;
  const double ramp_internal = libsumo::Lane::getLength(libsumo::Lane::getLinks("ramp_0").at(0).approachedInternal);
  if (lane == "ramp_0") return g.acc_start - ramp_internal - (libsumo::Lane::getLength("ramp_0") - pos);
  return -1e9;  // inside a junction: not compared
}

/// The lane one-hot index the scenario defines (0 acceleration lane or ramp, 1 + i main lane i), -1 in a junction.
int expected_lane(const std::string& id) {
  const std::string lane = libsumo::Vehicle::getLaneID(id);
  const int index = libsumo::Vehicle::getLaneIndex(id);
  if (lane[0] == ':') return -1;
  if (lane.rfind("ramp_", 0) == 0) return 0;
  if (lane.rfind("acc_", 0) == 0) return index;
  return 1 + index;
}

struct EpisodeEnd {
  bool done = false;
  int steps = 0;
};

/// Runs one episode with `policy` (0 rule/passive: all keep; 1 random) and checks the
/// invariants every episode keeps at every step.
EpisodeEnd run_checked(MergeEnv& env, std::uint64_t seed, bool random) {
  env.reset(seed);
  grl_test::MergeRandomActions rng(static_cast<std::uint32_t>(seed));
  const MergeEnv::actions_type keep = MergeEnv::actions_type::Zero();
  std::set<std::string> ids;
  for (;;) {
    const grl::StepResult r = env.step(random ? rng.next() : keep);
    const auto& m = env.metrics();
    REQUIRE(m.merges <= m.ramp_vehicles);
    REQUIRE(m.clean_merges <= m.merges);
    REQUIRE(m.departed <= MergeEnv::num_nodes);
    for (int i = 0; i < MergeEnv::num_nodes; ++i) {
      // Slots fill in departure order, each with one vehicle for the episode.
      REQUIRE(env.vehicle_id(i).empty() == (i >= m.departed));
      if (i < m.departed) ids.insert(env.vehicle_id(i));
      REQUIRE(env.observation().mask(i) == (env.slots().present_av(i) ? 1 : 0));
    }
    REQUIRE(ids.size() == static_cast<std::size_t>(m.departed));
    if (r.done || r.truncated) {
      CHECK(r.done != r.truncated);
      return {r.done, m.steps};
    }
  }
}

}  // namespace

TEST_CASE("merge network: lanes, connections and offsets as SUMO built them") {
  MergeEnv env(grl_test::merge_config("merge_network", MergeDensity::medium));
  env.reset(1);
  CHECK(libsumo::Edge::getLaneNumber("in") == 2);
  CHECK(libsumo::Edge::getLaneNumber("acc") == 3);
  CHECK(libsumo::Edge::getLaneNumber("out") == 2);
  CHECK(libsumo::Edge::getLaneNumber("ramp") == 1);
  CHECK(libsumo::Lane::getLinks("acc_0").empty());  // the acceleration lane ends
  CHECK(libsumo::Lane::getLinks("ramp_0").at(0).approachedLane == "acc_0");
  CHECK(libsumo::Lane::getLinks("in_1").at(0).approachedLane == "acc_2");
  CHECK(libsumo::Lane::getLinks("acc_1").at(0).approachedLane == "out_0");
  const auto internal = [](const char* from) {
    return libsumo::Lane::getLength(libsumo::Lane::getLinks(from).at(0).approachedInternal);
  };
  const auto& g = env.geometry();
  CHECK(g.acc_start == doctest::Approx(libsumo::Lane::getLength("in_0") + internal("in_0")));
  CHECK(g.acc_end == doctest::Approx(g.acc_start + libsumo::Lane::getLength("acc_0")));
  CHECK(g.out_start == doctest::Approx(g.acc_start + libsumo::Lane::getLength("acc_1") + internal("acc_1")));
  CHECK(env.road_length() == doctest::Approx(g.out_start + libsumo::Lane::getLength("out_0")));
  CHECK(env.acceleration_lane_start() == g.acc_start);
  CHECK(env.acceleration_lane_end() == g.acc_end);
  // The junctions take a few metres of the configured 200 / 100 / 300 m.
  CHECK(g.acc_start == doctest::Approx(200.0).epsilon(0.02));
  CHECK(g.acc_length() == doctest::Approx(100.0).epsilon(0.08));
  CHECK(env.road_length() == doctest::Approx(600.0).epsilon(0.01));
  CHECK(libsumo::Lane::getLength("ramp_0") == doctest::Approx(150.0).epsilon(0.03));
}

TEST_CASE("merge episodes: rule, passive and random at each density end with consistent metrics") {
  for (const MergeDensity d : densities) {
    CAPTURE(static_cast<int>(d));
    {
      MergeEnv rule(grl_test::merge_config("merge_rule", d, ControlMode::rule_based));
      const EpisodeEnd e = run_checked(rule, 3, false);
      const auto& m = rule.metrics();
      CHECK(m.collisions == 0);
      CHECK(m.merges > 0);
      CHECK(m.actions_total() == 0);  // SUMO steers the AVs
      CHECK(m.merge_success() > 0.0);
      // The merged vehicles' time loss is each at most the episode's length.
      CHECK(m.ramp_delay_s() <= m.agent_time_s + 1.0);
      CHECK(e.done);
      CHECK(m.departed == MergeEnv::num_nodes);
      CHECK(m.arrived == MergeEnv::num_nodes);
      CHECK(m.merges == MergeEnv::num_ramp);
    }
    {
      // All keep under RL: the ramp's AVs never change lane and stop at the acceleration lane's end.
      MergeEnv passive(grl_test::merge_config("merge_passive", d));
      run_checked(passive, 3, false);
      const auto& m = passive.metrics();
      CHECK(m.merge_failures > 0);
      CHECK(m.actions_requested[0] == m.actions_total());
      CHECK(m.actions_total() > 0);
    }
    {
      MergeEnv random(grl_test::merge_config("merge_random", d, ControlMode::rl_safe));
      run_checked(random, 3, true);
      const auto& m = random.metrics();
      for (int a = 0; a < 5; ++a) CHECK(m.actions_requested[a] > 0);
      CHECK(m.av_lane_changes > 0);
    }
  }
}

TEST_CASE("merge observation agrees with libsumo's getters") {
  MergeEnv env(grl_test::merge_config("merge_getters", MergeDensity::hard));
  env.reset(5);
  grl_test::MergeRandomActions rng(5);
  int compared = 0, on_ramp = 0, in_acc = 0;
  for (int step = 0; step < 600; ++step) {
    const grl::StepResult r = env.step(rng.next());
    if (step % 7 == 0) {
      const auto& o = env.observation();
      const auto& g = env.geometry();
      for (int i = 0; i < MergeEnv::num_nodes; ++i) {
        if (!env.slots().present(i)) {
          CHECK(o.features.row(i).isZero());
          continue;
        }
        const std::string& id = env.vehicle_id(i);
        CAPTURE(id);
        CHECK(o.features(i, 0) == doctest::Approx(libsumo::Vehicle::getSpeed(id) / 30.0).epsilon(1e-5));
        CHECK(o.features(i, 5) == (id.rfind("ramp_", 0) == 0 ? 1.0f : 0.0f));
        CHECK(o.features(i, 7) == (id.find("_av.") != std::string::npos ? 1.0f : 0.0f));
        const int lane = expected_lane(id);
        if (lane < 0) continue;  // inside a junction
        for (int l = 0; l < 3; ++l) CHECK(o.features(i, 2 + l) == (l == lane ? 1.0f : 0.0f));
        const double x = expected_x(env, id);
        CHECK(o.features(i, 1) == doctest::Approx(x / env.road_length()).epsilon(1e-5));
        const double to_end = lane == 0 ? (g.acc_end - x) / g.acc_length() : 0.0;
        CHECK(o.features(i, 6) == doctest::Approx(to_end).epsilon(1e-5));
        on_ramp += libsumo::Vehicle::getLaneID(id) == "ramp_0" ? 1 : 0;
        in_acc += libsumo::Vehicle::getLaneID(id) == "acc_0" ? 1 : 0;
        ++compared;
      }
    }
    if (r.done || r.truncated) break;
  }
  CHECK(compared > 500);
  CHECK(on_ramp > 10);
  CHECK(in_acc > 10);
}

namespace {
/// A main-road AV running fast on a normal edge of the road's first half: its slot, id, speed.
struct FastAv {
  int slot = -1;
  std::string id;
  double speed = 0.0;
};

/// Steps `env` with no-ops until such an AV is on the road (slot -1 when none comes).
FastAv first_fast_main_av(MergeEnv& env, MergeEnv::actions_type& a) {
  for (int step = 0; step < 400; ++step) {
    env.step(a);
    for (int i = 0; i < MergeEnv::num_nodes; ++i) {
      const std::string& id = env.vehicle_id(i);
      const auto s = static_cast<std::size_t>(i);
      if (env.slots().present_av(i) && id.rfind("main_av", 0) == 0 && env.slots().edge_lanes[s] > 0 &&
          env.slots().x[s] < 100.0 && env.slots().speed[s] > 20.0)
        return {i, id, libsumo::Vehicle::getSpeed(id)};
    }
  }
  return {};
}
}  // namespace

TEST_CASE("merge actions: under speed_hold=step a slower lasts while it is asked for") {
  MergeEnv env(grl_test::merge_config("merge_speed_step", MergeDensity::easy));
  REQUIRE(env.config().speed_hold == MergeSpeedHold::step);
  env.reset(2);
  MergeEnv::actions_type a = MergeEnv::actions_type::Zero();
  const auto [av, id, v0] = first_fast_main_av(env, a);
  REQUIRE(av >= 0);
  a(av) = 4;  // slower, ten steps in a row: 2 m/s below the speed of each step
  for (int k = 0; k < 10; ++k) env.step(a);
  const double slowed = libsumo::Vehicle::getSpeed(id);
  CHECK(slowed < v0 - 2.0);
  CHECK(env.slots().speed_set[static_cast<std::size_t>(av)]);
  a(av) = 0;  // keep: SUMO's car following takes over again and speeds it up
  env.step(a);
  CHECK_FALSE(env.slots().speed_set[static_cast<std::size_t>(av)]);
  for (int k = 0; k < 30; ++k) env.step(a);
  CHECK(libsumo::Vehicle::getSpeed(id) > slowed + 1.0);
}

TEST_CASE("merge actions: under speed_hold=held slower and faster set a held target speed, a bad action throws") {
  MergeScenarioConfig config = grl_test::merge_config("merge_speed", MergeDensity::easy);
  config.speed_hold = MergeSpeedHold::held;
  MergeEnv env(config);
  env.reset(2);
  MergeEnv::actions_type a = MergeEnv::actions_type::Zero();
  const auto [av, id, v0] = first_fast_main_av(env, a);
  REQUIRE(av >= 0);
  a(av) = 4;  // slower, once
  env.step(a);
  a(av) = 0;  // keep: the target stays
  double slow = v0;
  for (int k = 0; k < 25; ++k) {
    env.step(a);
    const double v = libsumo::Vehicle::getSpeed(id);
    CHECK(v >= v0 - 2.0 - 1e-6);
    CHECK(v <= slow + 1e-9);
    slow = v;
  }
  CHECK(slow == doctest::Approx(v0 - 2.0).epsilon(0.01));
  a(av) = 3;  // faster, once: the current speed + 2
  env.step(a);
  a(av) = 0;
  // IDM approaches a commanded speed as its desired speed: asymptotically, never above it.
  const double target = std::min(slow + 2.0, 30.0);
  double previous = slow;
  for (int k = 0; k < 60; ++k) {
    env.step(a);
    const double v = libsumo::Vehicle::getSpeed(id);
    CHECK(v <= target + 1e-6);
    CHECK(v >= previous - 1e-9);
    previous = v;
  }
  CHECK(previous == doctest::Approx(target).epsilon(0.02));
  CHECK(env.metrics().actions_requested[3] >= 1);
  CHECK(env.metrics().actions_requested[4] >= 1);

  a(av) = 5;
  try {
    env.step(a);
    FAIL("action 5 was accepted");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("action 5 for AV slot " + std::to_string(av)) != std::string::npos);
  }
  CHECK(env.commands_sent() == 0);  // refused before any command went out
  a(av) = 0;
  CHECK_NOTHROW(env.step(a));  // the episode goes on
}

TEST_CASE("merge lane-change modes: AVs 512 under the agent, SUMO's default 1621 for HVs and rule-based AVs") {
  for (const ControlMode mode : {ControlMode::rl, ControlMode::rule_based}) {
    MergeEnv env(grl_test::merge_config("merge_modes", MergeDensity::medium, mode));
    env.reset(1);
    MergeEnv::actions_type keep = MergeEnv::actions_type::Zero();
    int avs = 0, hvs = 0;
    for (int step = 0; step < 200; ++step) env.step(keep);
    for (int i = 0; i < MergeEnv::num_nodes; ++i) {
      if (!env.slots().present(i)) continue;
      const bool av = env.slots().av[static_cast<std::size_t>(i)];
      const int expected = av && mode == ControlMode::rl ? 512 : 1621;
      CHECK(libsumo::Vehicle::getLaneChangeMode(env.vehicle_id(i)) == expected);
      (av ? avs : hvs)++;
    }
    CHECK(avs > 0);
    CHECK(hvs > 0);
  }
}

TEST_CASE("merge episodes: the same seed twice gives the same episode") {
  MergeEnv env(grl_test::merge_config("merge_determinism", MergeDensity::medium));
  const grl_test::MergeEpisodeTrace a = grl_test::record_merge_episode(env, 4, 11);
  const grl_test::MergeEpisodeTrace b = grl_test::record_merge_episode(env, 4, 11);
  const grl_test::MergeEpisodeTrace c = grl_test::record_merge_episode(env, 5, 11);
  CHECK(a.steps == b.steps);
  CHECK(a.metrics.ramp_delay_s() == b.metrics.ramp_delay_s());
  CHECK(a.metrics.mean_speed() == b.metrics.mean_speed());
  CHECK(a.metrics.emergency_brakes == b.metrics.emergency_brakes);
  CHECK(a.steps != c.steps);
}

TEST_CASE("merge densities: the rule baseline over seeds 1-5 congests more with each level, without collisions") {
  // The table of docs/semantics.md ("The merge scenario"): run with -s to print it.
  double previous_delay = -1.0, previous_speed = 1e9;
  for (const MergeDensity d : densities) {
    MergeEnv env(grl_test::merge_config("merge_baseline", d, ControlMode::rule_based));
    double success = 0.0, delay = 0.0, speed = 0.0, throughput = 0.0, brakes = 0.0;
    int collisions = 0, done = 0;
    constexpr int seeds = 5;
    for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
      done += run_checked(env, seed, false).done ? 1 : 0;
      const auto& m = env.metrics();
      success += m.merge_success() / seeds;
      delay += m.ramp_delay_s() / seeds;
      speed += m.mean_speed() / seeds;
      throughput += m.throughput_vph() / seeds;
      brakes += static_cast<double>(m.emergency_brakes) / seeds;
      collisions += m.collisions;
    }
    MESSAGE(grl::sumo::merge_density_names[static_cast<std::size_t>(d)]
            << ": merge success " << success << ", ramp delay " << delay << " s, mean speed " << speed
            << " m/s, throughput " << throughput << " veh/h, emergency brakes " << brakes << ", collisions "
            << collisions << ", done " << done << "/" << seeds);
    CHECK(collisions == 0);
    CHECK(delay > previous_delay);
    CHECK(speed < previous_speed);
    previous_delay = delay;
    previous_speed = speed;
  }
}
