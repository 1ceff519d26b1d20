// Episodes with real SUMO: protocol, metrics against the step log, tensors against libsumo's
// getters, lane-change penalty recomputed from the observations, determinism, modes.
#include "sumo_test_support.hpp"

#include <libsumo/Lane.h>
#include <libsumo/Simulation.h>
#include <libsumo/Vehicle.h>

#include <doctest/doctest.h>

#include <array>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

using grl::sumo::ControlMode;
using grl_test::Env;

namespace {

int lane_of(const Env::observation_type& o, int i) {
  for (int l = 0; l < Env::num_lanes; ++l) {
    if (o.features(i, 2 + l) == 1.0f) return l;
  }
  return -1;
}

/// The intention term (docs/semantics.md) of AV slot i, from the observation alone: X, lane and ramp
/// from the features, the edge from X and the network's edge offsets.
double expected_intention(const Env& env, const Env::observation_type& o, int i) {
  const auto& c = env.config();
  const double x = static_cast<double>(o.features(i, 1)) * c.highway_length;
  const int lane = lane_of(o, i);
  const int ramp = o.features(i, 7) == 1.0f ? 1 : 0;
  int edge = -1;  // inside a junction: no term
  for (int k = 0; k < 3; ++k) {
    const double end = k < 2 ? env.junction_offset(k + 1) : env.road_length();
    if (x >= env.highway_edge_offset(k) - 1e-3 && x <= end + 1e-3) edge = k;
  }
  const double r0 = c.ramp_positions[0], r1 = c.ramp_positions[1];
  if (ramp == 0 && edge == 0) return lane == 0 ? (r0 - x) / r0 : lane == 2 ? -(1.0 - (r0 - x) / r0) : 0.0;
  if (ramp == 1 && edge == 0) return lane == 0 ? (r0 - x) / r0 - 1.0 : 0.0;
  if (ramp == 1 && edge == 1) return lane == 0 ? (r1 - x) / (r1 - r0) : lane == 2 ? -(1.0 - (r1 - x) / (r1 - r0)) : 0.0;
  return 0.0;
}

/// Runs an episode, checking per step what can be checked from the outside, and returns the
/// number of agent steps. `recompute_lane_changes`: P_LC from the observations' lane one-hot.
struct EpisodeLog {
  std::vector<double> rewards;
  std::vector<grl::sumo::RewardTerms> terms;
  std::set<int> seen_slots;
  double av_speed_sum = 0.0;  // from the features
  long av_speed_samples = 0;
  bool done = false;
  bool truncated = false;
  long requested[3] = {0, 0, 0};  // actions of AVs that could act (on an edge), per action
  int penalised_changes = 0;
  int reversals = 0;  // changes back within 5 s of the previous change, from the lane one-hot
  int shortest_change_gap = std::numeric_limits<int>::max();  // agent steps between an AV's changes
  int held = 0;       // lane changes held back by min_lane_change_interval
  double intention_abs_sum = 0.0;
};

EpisodeLog run_episode(Env& env, std::uint64_t seed, std::uint32_t action_seed) {
  EpisodeLog log;
  grl_test::RandomActions actions(action_seed);
  const auto& cfg = env.config();
  Env::observation_type prev = env.reset(seed);
  std::array<int, Env::num_nodes> last_change;
  last_change.fill(-1000000);
  std::array<int, Env::num_nodes> last_direction{};
  const int reversal_steps = static_cast<int>(std::lround(5.0 / cfg.step_length));
  for (int t = 1;; ++t) {
    const auto& a = actions.next();
    for (int i = Env::num_hv; i < Env::num_nodes; ++i)
      if (env.slots().present(i) && env.slots().segment[static_cast<std::size_t>(i)] >= 0) ++log.requested[a(i)];
    const grl::StepResult r = env.step(a);
    const auto& o = env.observation();
    const auto& terms = env.reward_terms();
    // The per-AV shares add up to the step's team reward (no exit bonus by default), and
    // only AV slots present after the step get one.
    REQUIRE(env.agent_rewards().sum() == doctest::Approx(r.reward).epsilon(1e-9));
    for (int i = 0; i < Env::num_nodes; ++i)
      if (o.mask(i) == 0) REQUIRE(env.agent_rewards()(i) == 0.0);
    log.rewards.push_back(r.reward);
    log.terms.push_back(terms);
    const auto& w = cfg.weights;
    REQUIRE(r.reward == doctest::Approx(w.intention * terms.intention + w.average_speed * terms.average_speed -
                                        w.lane_change * terms.lane_change - w.collision * terms.collision));
    int penalised = 0;
    double speed = 0.0, intention = 0.0;
    int avs = 0;
    for (int i = 0; i < Env::num_nodes; ++i) {
      if (o.adjacency(i, i) == 1) log.seen_slots.insert(i);
      if (o.mask(i) == 0) continue;
      speed += o.features(i, 0);
      ++avs;
      intention += expected_intention(env, o, i);
      if (prev.mask(i) == 1 && lane_of(prev, i) != lane_of(o, i)) {
        const auto si = static_cast<std::size_t>(i);
        const int direction = lane_of(o, i) > lane_of(prev, i) ? 1 : -1;
        penalised += (t - last_change[si] < cfg.lane_change_window) ? 1 : 0;
        log.shortest_change_gap = std::min(log.shortest_change_gap, t - last_change[si]);
        log.reversals += (direction == -last_direction[si] && t - last_change[si] <= reversal_steps) ? 1 : 0;
        last_change[si] = t;
        last_direction[si] = direction;
      }
    }
    log.av_speed_sum += speed * cfg.av_max_speed;
    log.av_speed_samples += avs;
    if (avs > 0) REQUIRE(terms.average_speed == doctest::Approx(speed / avs).epsilon(1e-5));
    REQUIRE(terms.lane_change == penalised);
    REQUIRE(terms.intention == doctest::Approx(intention).epsilon(1e-4));
    log.intention_abs_sum += std::abs(intention);
    log.penalised_changes += penalised;
    for (const auto command : env.slots().command) log.held += command == grl::sumo::CommandStatus::held ? 1 : 0;
    prev = o;
    if (r.done || r.truncated) {
      log.done = r.done;
      log.truncated = r.truncated;
      break;
    }
  }
  return log;
}

void check_metrics_match_log(const Env& env, const EpisodeLog& log) {
  const auto& m = env.metrics();
  CHECK(m.steps == static_cast<int>(log.rewards.size()));
  double total = 0.0, collisions = 0.0;
  for (double r : log.rewards) total += r;
  for (const auto& t : log.terms) collisions += t.collision;
  CHECK(m.total_reward == doctest::Approx(total));
  CHECK(m.collisions >= collisions);  // metrics also count the warm-up
  CHECK(m.av_speed_samples == log.av_speed_samples);
  CHECK(m.lane_change_reversals == log.reversals);
  CHECK(m.mean_av_speed() == doctest::Approx(log.av_speed_sum / static_cast<double>(log.av_speed_samples)).epsilon(1e-5));
  CHECK(m.departed_hv == Env::num_hv);
  CHECK(m.departed_av == Env::num_av);
  CHECK(m.own_ramp_exits + m.wrong_ramp_exits + m.highway_end_exits == Env::num_av);
  // Requested actions are counted where grl steers, per action, for AVs that could act.
  const bool steered = !grl::sumo::sumo_steers_avs(env.mode());
  for (int k = 0; k < 3; ++k) CHECK(m.actions_requested[k] == (steered ? log.requested[k] : 0));
  if (env.mode() != ControlMode::rl_safe) CHECK(m.commands_blocked == 0);
  CHECK(log.seen_slots.size() == static_cast<std::size_t>(Env::num_nodes));  // all 40 appeared
}

}  // namespace

TEST_CASE("rule-based episode: all 40 vehicles appear, ends with every AV gone, plausible exits") {
  Env env(grl_test::sumo_config("episode_rule", ControlMode::rule_based));
  const EpisodeLog log = run_episode(env, 11, 1);
  CHECK(log.done);
  CHECK_FALSE(log.truncated);
  CHECK(env.observation().mask.cast<int>().sum() == 0);
  check_metrics_match_log(env, log);
  const auto& m = env.metrics();
  // LC2013 with the ramp in the route: most AVs exit at their ramp (measured: about 10.7 of
  // 20 in the reference's setting; this scenario's paper values give more).
  CHECK(m.own_ramp_exits >= 8);
  CHECK(m.wrong_ramp_exits == 0);
  CHECK(m.steps > 300);
  CHECK(m.steps < env.config().horizon);
  CHECK(m.mean_av_speed() > 5.0);
  CHECK(m.mean_av_speed() <= env.config().av_max_speed * 1.2);
  CHECK(env.episode_over());
  CHECK_THROWS_AS(env.step(Env::actions_type::Ones()), std::logic_error);
}

TEST_CASE("RL episode under random actions: metrics, intention and lane-change terms match the step log") {
  Env env(grl_test::sumo_config("episode_rl"));
  const EpisodeLog log = run_episode(env, 5, 2);
  CHECK(log.done);
  check_metrics_match_log(env, log);
  CHECK(log.penalised_changes > 0);  // random actions change lanes often
  CHECK(log.reversals > 0);          // and back
  CHECK(log.intention_abs_sum > 1.0);
  const auto& m = env.metrics();
  CHECK(m.own_ramp_exits >= 1);
  CHECK(m.highway_end_exits >= 1);  // random lane choice misses ramps
  CHECK(m.wrong_ramp_exits == 0);   // the router only ever sends an AV to its own ramp
  CHECK(log.held == 0);
}

TEST_CASE("min_lane_change_interval: no AV changes lane twice within it, the requests in between are held") {
  auto cfg = grl_test::sumo_config("episode_interval");
  cfg.min_lane_change_interval = 6.0;  // 60 steps, beyond the 5 s of a reversal
  Env env(cfg);
  const EpisodeLog log = run_episode(env, 5, 2);
  CHECK(log.done);
  check_metrics_match_log(env, log);
  CHECK(log.held > 0);
  CHECK(log.shortest_change_gap >= 60);
  CHECK(log.shortest_change_gap < 1000);  // some AV did change twice
  CHECK(log.reversals == 0);
  CHECK(log.penalised_changes == 0);  // w_LC's window (50 steps) lies within the interval
}

TEST_CASE("tensors at sampled steps equal libsumo's getters, adjacency and mask rules hold") {
  Env env(grl_test::sumo_config("episode_tensors"));
  const auto& cfg = env.config();
  grl_test::RandomActions actions(3);
  env.reset(21);
  int checked_rows = 0;
  for (int t = 1; t <= 1500; ++t) {
    const grl::StepResult r = env.step(actions.next());
    if (r.done || r.truncated) break;
    if (t % 37 != 0) continue;
    const auto& o = env.observation();
    CHECK(o.adjacency == o.adjacency.transpose());
    const auto live = libsumo::Vehicle::getIDList();
    for (int i = 0; i < Env::num_nodes; ++i) {
      const std::string& id = env.vehicle_id(i);
      const bool in_sim = !id.empty() && std::find(live.begin(), live.end(), id) != live.end();
      const std::string road = in_sim ? libsumo::Vehicle::getRoadID(id) : "";
      const bool on_highway = road.rfind("highway_", 0) == 0 || road.rfind(":highway_", 0) == 0;
      CAPTURE(id);
      CAPTURE(road);
      CHECK((o.adjacency(i, i) == 1) == on_highway);  // self-loop exactly for present vehicles
      CHECK((o.mask(i) == 1) == (on_highway && i >= Env::num_hv));
      if (!on_highway) {
        CHECK(o.features.row(i).isZero());
        CHECK(o.adjacency.row(i).cast<int>().sum() == 0);
        continue;
      }
      const double vmax = i >= Env::num_hv ? cfg.av_max_speed : cfg.hv_max_speed;
      CHECK(o.features(i, 0) * vmax == doctest::Approx(libsumo::Vehicle::getSpeed(id)).epsilon(1e-5));
      if (road[0] != ':') {  // inside a junction the lane of the edge before is kept
        CHECK(lane_of(o, i) == libsumo::Vehicle::getLaneIndex(id));
        // Along the (straight) highway X is the x coordinate of the vehicle's front.
        CHECK(o.features(i, 1) * cfg.highway_length ==
              doctest::Approx(libsumo::Vehicle::getPosition(id).x).epsilon(1e-4));
        ++checked_rows;
      }
      for (int j = 0; j < Env::num_nodes; ++j) {
        if (j == i || o.adjacency(j, j) == 0) continue;
        const bool av_i = i >= Env::num_hv, av_j = j >= Env::num_hv;
        const double dx = std::abs(o.features(i, 1) - o.features(j, 1)) * cfg.highway_length;
        const bool expected = (av_i && av_j) || (av_i != av_j && dx < cfg.sensing_range);
        if (std::abs(dx - cfg.sensing_range) > 1e-3) CHECK((o.adjacency(i, j) == 1) == expected);
      }
    }
  }
  CHECK(checked_rows > 200);
}

TEST_CASE("same seed and actions give identical trajectories, different seeds differ") {
  Env env(grl_test::sumo_config("episode_determinism"));
  auto record = [&](std::uint64_t seed) {
    std::vector<Env::observation_type> obs{env.reset(seed)};
    std::vector<double> rewards;
    grl_test::RandomActions actions(9);
    for (int t = 0; t < 600; ++t) {
      const grl::StepResult r = env.step(actions.next());
      obs.push_back(env.observation());
      rewards.push_back(r.reward);
      if (r.done || r.truncated) break;
    }
    return std::make_pair(obs, rewards);
  };
  const auto a = record(42);
  const auto b = record(42);
  REQUIRE(a.first.size() == b.first.size());
  bool same = true;
  for (std::size_t k = 0; k < a.first.size(); ++k) same = same && a.first[k] == b.first[k];
  CHECK(same);
  CHECK(a.second == b.second);
  const auto c = record(43);
  bool differ = c.first.size() != a.first.size() || c.second != a.second;
  for (std::size_t k = 0; !differ && k < a.first.size(); ++k) differ = !(a.first[k] == c.first[k]);
  CHECK(differ);
}

TEST_CASE("modes: lane-change modes per control mode, the safe RL mode runs an episode") {
  for (ControlMode mode : {ControlMode::rl, ControlMode::rl_safe, ControlMode::rule_based,
                           ControlMode::rule_based_reference}) {
    // One environment at a time: libsumo is one simulation per process.
    Env env(grl_test::sumo_config("episode_modes", mode));
    CHECK(env.mode() == mode);
    env.reset(4);
    grl_test::RandomActions actions(4);
    grl::StepResult r;
    int commands = 0;
    long attempts = 0;  // requests that would change the lane (not clamped at an edge of the road)
    do {
      const auto& a = actions.next();
      for (int i = Env::num_hv; i < Env::num_nodes; ++i) {
        const auto si = static_cast<std::size_t>(i);
        if (!env.slots().present(i) || env.slots().segment[si] < 0) continue;
        const int lane = env.slots().lane[si];
        attempts += (a(i) == 0 && lane < Env::num_lanes - 1) || (a(i) == 2 && lane > 0);
      }
      r = env.step(a);
      commands += env.commands_sent();
    } while (!r.done && !r.truncated && env.metrics().steps < 300);
    // The safety filter drops some attempts (counted), every other mode none; when SUMO
    // steers nothing is attempted.
    if (mode == ControlMode::rl_safe) {
      CHECK(env.metrics().commands_blocked > 0);
      CHECK(commands + env.metrics().commands_blocked == attempts);
    } else if (!grl::sumo::sumo_steers_avs(mode)) {
      CHECK(env.metrics().commands_blocked == 0);
      CHECK(commands == attempts);
    }
    for (int i = 0; i < Env::num_nodes; ++i) {
      if (!env.slots().present(i)) continue;
      const int expected = i < Env::num_hv ? env.config().hv_lane_change_mode
                           : grl::sumo::sumo_steers_avs(mode) ? env.config().av_rule_lane_change_mode
                                                             : 512;
      CHECK(libsumo::Vehicle::getLaneChangeMode(env.vehicle_id(i)) == expected);
    }
    if (mode == ControlMode::rule_based) {
      CHECK(commands == 0);
      int checked = 0;
      for (int i = Env::num_hv; i < Env::num_nodes; ++i) {
        if (!env.slots().present(i)) continue;
        const std::string ramp = "off_ramp_" + std::to_string(env.slots().ramp[static_cast<std::size_t>(i)]);
        CHECK(libsumo::Vehicle::getRoute(env.vehicle_id(i)).back() == ramp);
        ++checked;
      }
      CHECK(checked > 0);
    } else if (mode == ControlMode::rule_based_reference) {
      // LC2013 steers; the reference router gives an AV either the through route or, once it
      // was in lane 0 before its ramp, its own exit: never another ramp.
      CHECK(commands == 0);
      int checked = 0;
      for (int i = Env::num_hv; i < Env::num_nodes; ++i) {
        if (!env.slots().present(i)) continue;
        const std::string own = "off_ramp_" + std::to_string(env.slots().ramp[static_cast<std::size_t>(i)]);
        const std::string last = libsumo::Vehicle::getRoute(env.vehicle_id(i)).back();
        CHECK((last == "highway_2" || last == own));
        ++checked;
      }
      CHECK(checked > 0);
    } else {
      CHECK(commands > 0);
    }
  }
}

TEST_CASE("reference_code preset: its speeds normalise the features and HV-HV edges appear") {
  auto c = grl::sumo::reference_code_preset();
  c.work_dir = grl_test::sumo_config("episode_reference").work_dir;
  Env env(c);
  grl_test::RandomActions actions(12);
  env.reset(3);
  int hv_hv_edges = 0;
  for (int t = 0; t < 600; ++t) {
    const grl::StepResult r = env.step(actions.next());
    const auto& o = env.observation();
    for (int i = 0; i < Env::num_hv; ++i) {
      if (o.adjacency(i, i) == 0) continue;
      CHECK(o.features(i, 0) * c.hv_max_speed == doctest::Approx(libsumo::Vehicle::getSpeed(env.vehicle_id(i))).epsilon(1e-5));
      for (int j = i + 1; j < Env::num_hv; ++j) {
        if (o.adjacency(j, j) == 0) continue;
        const bool near = std::abs(o.features(i, 1) - o.features(j, 1)) * c.highway_length < c.sensing_range - 1e-3;
        if (near) CHECK(o.adjacency(i, j) == 1);
        hv_hv_edges += o.adjacency(i, j);
      }
    }
    if (r.done || r.truncated) break;
  }
  CHECK(hv_hv_edges > 0);
}
