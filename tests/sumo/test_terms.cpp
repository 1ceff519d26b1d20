// Reward terms and graph tensors on constructed slot tables (no simulator): values by hand.
#include "alloc_counter.hpp"

#include <grl/sumo/ramp/observation.hpp>
#include <grl/sumo/ramp/reward.hpp>
#include <grl/sumo/ramp/roads.hpp>

#include <doctest/doctest.h>

using namespace grl::sumo;
using Sizes = PaperRampSizes;
using Table = SlotTable<Sizes>;
using Obs = grl::GraphObservation<Sizes::num_nodes, Sizes::num_features, float>;

namespace {
constexpr int av0 = Sizes::num_hv;  // first AV slot

void put(Table& t, int slot, int ramp, double x, int lane, int segment, double speed) {
  const auto s = static_cast<std::size_t>(slot);
  t.status[s] = SlotStatus::on_road;
  t.ramp[s] = static_cast<std::int8_t>(ramp);
  t.x[s] = x;
  t.lane[s] = static_cast<std::int8_t>(lane);
  t.segment[s] = static_cast<std::int8_t>(segment);
  t.speed[s] = speed;
}
}  // namespace

TEST_CASE("intention reward: own segment, lane 0 earns (x_ramp - x)/segment, leftmost lane costs") {
  const RampScenarioConfig c;  // ramps at 200 and 400
  // Ramp 0, 50 m along highway_0: val = 150/200.
  CHECK(intention_reward(0, 0, 0, 3, 50.0, c) == doctest::Approx(0.75));
  CHECK(intention_reward(0, 0, 2, 3, 50.0, c) == doctest::Approx(-0.25));
  CHECK(intention_reward(0, 0, 1, 3, 50.0, c) == 0.0);
  // Ramp 1 on highway_1 at 300 m: val = 100/200.
  CHECK(intention_reward(1, 1, 0, 3, 300.0, c) == doctest::Approx(0.5));
  CHECK(intention_reward(1, 1, 2, 3, 350.0, c) == doctest::Approx(-0.75));
  // Ramp 1 in lane 0 before ramp 0, at 150 m: val - 1 = 0.25 - 1.
  CHECK(intention_reward(1, 0, 0, 3, 150.0, c) == doctest::Approx(-0.75));
  CHECK(intention_reward(1, 0, 2, 3, 150.0, c) == 0.0);
  // Past its ramp, or inside a junction (segment -1): nothing.
  CHECK(intention_reward(0, 1, 0, 3, 250.0, c) == 0.0);
  CHECK(intention_reward(0, -1, 0, 3, 199.0, c) == 0.0);
}

TEST_CASE("compute_reward: four terms, weighted as configured") {
  RampScenarioConfig c;
  c.weights = RewardWeights{2.0, 0.5, 0.25, 4.0};
  Table t;
  put(t, 0, -1, 60.0, 1, 0, 10.0);                           // HV: no term counts it
  put(t, av0, 0, 50.0, 0, 0, 0.5 * c.av_max_speed);          // +0.75
  put(t, av0 + 1, 1, 300.0, 2, 1, 1.0 * c.av_max_speed);     // -0.5
  put(t, av0 + 2, 1, 210.0, 1, -1, 0.0);                     // junction: no intention
  t.lane_change_penalised[static_cast<std::size_t>(av0 + 1)] = true;
  t.lane_change_penalised[0] = true;                          // an HV's change is not an AV's
  const RewardTerms r = compute_reward(t, c, 2);
  CHECK(r.intention == doctest::Approx(0.25));
  CHECK(r.average_speed == doctest::Approx(0.5));  // (0.5 + 1 + 0) / 3
  CHECK(r.lane_change == 1.0);
  CHECK(r.collision == 2.0);
  CHECK(r.total == doctest::Approx(2.0 * 0.25 + 0.5 * 0.5 - 0.25 * 1.0 - 4.0 * 2.0));
  // Vehicles that left count nowhere.
  t.status[static_cast<std::size_t>(av0 + 1)] = SlotStatus::left;
  const RewardTerms r2 = compute_reward(t, c, 0);
  CHECK(r2.intention == doctest::Approx(0.75));
  CHECK(r2.average_speed == doctest::Approx(0.25));
  CHECK(r2.lane_change == 0.0);
  CHECK(compute_reward(Table{}, c, 0).total == 0.0);  // no AV: no NaN from an empty mean
}

TEST_CASE("compute_agent_rewards: each AV's share by hand, shares add up to the team total") {
  RampScenarioConfig c;
  c.weights = RewardWeights{2.0, 0.5, 0.25, 4.0};
  Table t;
  put(t, 0, -1, 60.0, 1, 0, 10.0);                        // HV, in a collision below
  put(t, av0, 0, 50.0, 0, 0, 0.5 * c.av_max_speed);       // R_I +0.75, v/vmax 0.5
  put(t, av0 + 1, 1, 300.0, 2, 1, 1.0 * c.av_max_speed);  // R_I -0.5, v/vmax 1, lane change
  put(t, av0 + 2, 1, 210.0, 1, -1, 0.0);                  // junction: R_I 0, v 0, collision
  t.lane_change_penalised[static_cast<std::size_t>(av0 + 1)] = true;
  t.collided[0] = true;
  t.collided[static_cast<std::size_t>(av0 + 2)] = true;
  Eigen::Array<double, Sizes::num_nodes, 1> r;
  compute_agent_rewards(t, c, r);
  // n = 3 AVs; the HV's collision is shared: 4 * (1/3) each.
  const double shared = 4.0 / 3.0;
  CHECK(r(av0) == doctest::Approx(2.0 * 0.75 + 0.5 * 0.5 / 3 - shared));
  CHECK(r(av0 + 1) == doctest::Approx(2.0 * -0.5 + 0.5 * 1.0 / 3 - 0.25 - shared));
  CHECK(r(av0 + 2) == doctest::Approx(-4.0 - shared));
  CHECK(r.head(Sizes::num_hv).isZero());
  CHECK(r.sum() == doctest::Approx(compute_reward(t, c, 2).total).epsilon(1e-12));

  // The exit bonus: +b at the own ramp, -b elsewhere, for AVs that left in this step only;
  // not part of the team total.
  c.agent_exit_bonus = 7.0;
  t.status[static_cast<std::size_t>(av0 + 3)] = SlotStatus::left;
  t.exit_event[static_cast<std::size_t>(av0 + 3)] = 1;
  t.status[static_cast<std::size_t>(av0 + 4)] = SlotStatus::left;
  t.exit_event[static_cast<std::size_t>(av0 + 4)] = -1;
  t.status[static_cast<std::size_t>(av0 + 5)] = SlotStatus::left;  // left earlier: no event
  compute_agent_rewards(t, c, r);
  CHECK(r(av0 + 3) == 7.0);
  CHECK(r(av0 + 4) == -7.0);
  CHECK(r(av0 + 5) == 0.0);
  CHECK(r(av0) == doctest::Approx(2.0 * 0.75 + 0.5 * 0.5 / 3 - shared));  // the others unchanged
  CHECK(r.sum() == doctest::Approx(compute_reward(t, c, 2).total).epsilon(1e-12));  // +7 and -7 cancel

  // The lane-change cost: every change of the AV's own, penalised by the window or not; not
  // part of the team total either.
  c.agent_lane_change_cost = 1.5;
  t.lane_changed[static_cast<std::size_t>(av0)] = true;      // outside the window
  t.lane_changed[static_cast<std::size_t>(av0 + 1)] = true;  // inside it: w_LC as well
  compute_agent_rewards(t, c, r);
  CHECK(r(av0) == doctest::Approx(2.0 * 0.75 + 0.5 * 0.5 / 3 - 1.5 - shared));
  CHECK(r(av0 + 1) == doctest::Approx(2.0 * -0.5 + 0.5 * 1.0 / 3 - 0.25 - 1.5 - shared));
  CHECK(r(av0 + 2) == doctest::Approx(-4.0 - shared));
  CHECK(r.sum() == doctest::Approx(compute_reward(t, c, 2).total - 3.0).epsilon(1e-12));
  c.agent_lane_change_cost = 0.0;
  t.lane_changed.fill(false);

  // The hard-brake cost: an AV's own onsets only (the HV's is no AV's share).
  c.agent_hard_brake_cost = 2.5;
  t.hard_brake[static_cast<std::size_t>(av0 + 2)] = true;
  t.hard_brake[0] = true;
  compute_agent_rewards(t, c, r);
  CHECK(r(av0) == doctest::Approx(2.0 * 0.75 + 0.5 * 0.5 / 3 - shared));
  CHECK(r(av0 + 2) == doctest::Approx(-4.0 - 2.5 - shared));
  CHECK(r.head(Sizes::num_hv).isZero());
  CHECK(r.sum() == doctest::Approx(compute_reward(t, c, 2).total - 2.5).epsilon(1e-12));
  c.agent_hard_brake_cost = 0.0;
  t.hard_brake.fill(false);

  // No AV on the highway: only exit events, no division by zero.
  Table empty;
  empty.status[static_cast<std::size_t>(av0)] = SlotStatus::left;
  empty.exit_event[static_cast<std::size_t>(av0)] = 1;
  compute_agent_rewards(empty, c, r);
  CHECK(r(av0) == 7.0);
  CHECK(r.allFinite());
}

TEST_CASE("build_observation: features, self-loops, AV-AV, AV-HV in range, mask") {
  RampScenarioConfig c;  // sensing range 20 m, no HV-HV edges
  Table t;
  put(t, 0, -1, 100.0, 2, 0, 0.5 * c.hv_max_speed);
  put(t, 1, -1, 110.0, 1, 0, 0.0);
  put(t, 2, -1, 400.0, 1, 2, 0.0);
  put(t, av0, 0, 115.0, 0, 0, c.av_max_speed);
  put(t, av0 + 5, 1, 300.0, 1, 1, 0.25 * c.av_max_speed);
  t.status[3] = SlotStatus::left;  // a vehicle that left is a zero row
  t.x[3] = 100.0;
  Obs obs;
  obs.features.setConstant(7.0f);  // stale content must be overwritten
  build_observation(t, c, obs);

  CHECK(obs.features(0, 0) == doctest::Approx(0.5));
  CHECK(obs.features(0, 1) == doctest::Approx(0.2));
  CHECK(obs.features(0, 2 + 2) == 1.0f);  // lane 2
  CHECK(obs.features(0, 5) == 1.0f);      // intention: HV
  CHECK(obs.features.row(0).sum() == doctest::Approx(0.5 + 0.2 + 2.0));
  CHECK(obs.features(av0, 0) == doctest::Approx(1.0));
  CHECK(obs.features(av0, 2) == 1.0f);      // lane 0
  CHECK(obs.features(av0, 6) == 1.0f);      // intention: ramp 0
  CHECK(obs.features(av0 + 5, 7) == 1.0f);  // intention: ramp 1
  CHECK(obs.features.row(3).isZero());
  CHECK(obs.features.row(4).isZero());

  for (int i : {0, 1, 2, av0, av0 + 5}) CHECK(obs.adjacency(i, i) == 1);
  CHECK(obs.adjacency(3, 3) == 0);
  CHECK(obs.adjacency(av0, av0 + 5) == 1);  // AV-AV at any distance
  CHECK(obs.adjacency(av0, 0) == 1);        // 15 m
  CHECK(obs.adjacency(av0, 1) == 1);        // 5 m
  CHECK(obs.adjacency(av0 + 5, 2) == 0);    // 100 m
  CHECK(obs.adjacency(0, 1) == 0);          // HV-HV off by default
  CHECK(obs.adjacency(av0, 3) == 0);        // left
  CHECK(obs.adjacency == obs.adjacency.transpose());
  CHECK(obs.adjacency.cast<int>().sum() == 5 + 2 * 3);

  CHECK(obs.mask(av0) == 1);
  CHECK(obs.mask(av0 + 5) == 1);
  CHECK(obs.mask.cast<int>().sum() == 2);

  c.hv_hv_edges = true;
  build_observation(t, c, obs);
  CHECK(obs.adjacency(0, 1) == 1);
  CHECK(obs.adjacency(1, 0) == 1);
  CHECK(obs.adjacency(0, 2) == 0);
}

TEST_CASE("building tensors and the reward allocates nothing") {
  RampScenarioConfig c;
  c.hv_hv_edges = true;
  Table t;
  for (int i = 0; i < Sizes::num_nodes; ++i) {
    put(t, i, Table::is_av(i) ? i % 2 : -1, 10.0 * i, i % 3, i % 3, 5.0);
  }
  Obs obs;
  const long before = grl_test::allocations();
  double sink = 0.0;
  for (int k = 0; k < 100; ++k) {
    build_observation(t, c, obs);
    sink += compute_reward(t, c, k % 2).total;
  }
  CHECK(grl_test::allocations() - before == 0);
  CHECK(sink != 0.0);
}

TEST_CASE("lane IDs parse into road kind, index and lane without allocating") {
  using detail::Road;
  const long before = grl_test::allocations();
  int lane = -7;
  Road r = detail::classify_lane("highway_1_2", &lane);
  CHECK(r.kind == Road::highway);
  CHECK(r.index == 1);
  CHECK(lane == 2);
  r = detail::classify_lane(":highway_2_1_0", &lane);
  CHECK(r.kind == Road::junction);
  CHECK(r.index == 2);
  r = detail::classify_lane("off_ramp_0_0", &lane);
  CHECK(r.kind == Road::off_ramp);
  CHECK(r.index == 0);
  CHECK(grl_test::allocations() - before == 0);
  for (const char* bad : {"", "highway_1", "highway__0", "ramp_0_0", "highway_1x_0", ":highway_1", "off_ramp_0_"}) {
    CAPTURE(bad);
    CHECK(detail::classify_lane(bad, &lane).kind == Road::unknown);
  }
}
