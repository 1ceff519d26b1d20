// The merge's pure parts on constructed slot tables (no simulator): features, edges, reward
// terms and their per-AV split by hand; validation messages; density inflows and flows.
#include <grl/sumo/merge/files.hpp>
#include <grl/sumo/merge/metrics.hpp>
#include <grl/sumo/merge/observation.hpp>
#include <grl/sumo/merge/reward.hpp>
#include <grl/sumo/merge/roads.hpp>
#include <grl/sumo/merge/scenario.hpp>
#include <grl/sumo/merge/validate.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

using namespace grl::sumo;
using Sizes = DefaultMergeSizes;
using Table = MergeSlotTable<Sizes>;
using Obs = grl::GraphObservation<Sizes::num_nodes, Sizes::num_features, float>;

namespace {

struct Vehicle {
  bool av = false;
  bool from_ramp = false;
  double x = 0.0;
  int lane = 1;  // the one-hot index: 0 acceleration lane, 1 + i main lane i
  double speed = 0.0;
};

void put(Table& t, int slot, const Vehicle& v) {
  const auto s = static_cast<std::size_t>(slot);
  t.status[s] = SlotStatus::on_road;
  t.av[s] = v.av;
  t.from_ramp[s] = v.from_ramp;
  t.x[s] = v.x;
  t.lane[s] = static_cast<std::int8_t>(v.lane);
  t.speed[s] = v.speed;
}

/// acc from 200 to 300 m, the road 600 m long.
MergeGeometry geometry() {
  MergeGeometry g;
  g.acc_start = 200.0;
  g.acc_end = 300.0;
  g.out_start = 308.0;
  g.road_length = 600.0;
  return g;
}

/// The ParameterError's key for `c`, or "" when it validates.
std::string refused_key(const MergeScenarioConfig& c) {
  try {
    validate(c);
  } catch (const grl::ParameterError& e) {
    return e.key();
  }
  return "";
}

}  // namespace

TEST_CASE("merge scenario: sizes, feature names and action names") {
  static_assert(MergeScenario<Sizes>::num_nodes == 64 && MergeScenario<Sizes>::num_features == 8);
  static_assert(Scenario<MergeScenario<Sizes>>);
  const std::vector<std::string_view> names(MergeScenario<Sizes>::feature_names.begin(),
                                            MergeScenario<Sizes>::feature_names.end());
  CHECK(names == std::vector<std::string_view>{"speed", "x", "lane_acc", "lane_0", "lane_1", "from_ramp",
                                               "to_merge_end", "is_av"});
  using Three = MergeScenario<MergeSizes<4, 2, 3>>;
  static_assert(Three::num_features == 9);
  CHECK(Three::feature_names[5] == "lane_2");
  CHECK(Three::feature_names[6] == "from_ramp");
  CHECK(MergeScenario<Sizes>::action_names[3] == "faster");
  CHECK(MergeScenario<Sizes>::action_names[4] == "slower");
}

TEST_CASE("merge observation: ego-only features, edges and mask from a slot table") {
  MergeScenarioConfig c;  // main limit 30 m/s, sensing range 50 m
  Table t;
  put(t, 0, {false, false, 150.0, 2, 15.0});  // HV on main lane 1
  put(t, 1, {true, true, 250.0, 0, 24.0});    // AV on the acceleration lane
  put(t, 2, {true, false, 190.0, 1, 30.0});   // AV on main lane 0
  put(t, 3, {false, true, 100.0, 0, 12.0});   // HV on the ramp
  put(t, 4, {true, false, 260.0, 1, 20.0});
  t.status[4] = SlotStatus::left;             // left: a zero row
  put(t, 5, {false, false, 170.0, 1, 6.0});   // HV near slot 2 and slot 0
  Obs o;
  o.features.setConstant(7.0f);
  build_merge_observation(t, geometry(), c, o);

  auto row = [&](int i) {
    std::vector<float> r;
    for (int f = 0; f < Sizes::num_features; ++f) r.push_back(o.features(i, f));
    return r;
  };
  CHECK(row(0) == std::vector<float>{0.5f, 0.25f, 0, 0, 1, 0, 0, 0});
  const std::vector<float> r1 = row(1);
  CHECK(r1[0] == doctest::Approx(0.8));
  CHECK(r1[1] == doctest::Approx(250.0 / 600.0));
  CHECK((r1[2] == 1.0f && r1[3] == 0.0f && r1[4] == 0.0f));
  CHECK(r1[5] == 1.0f);
  CHECK(r1[6] == doctest::Approx(0.5));  // (300 - 250) / 100
  CHECK(r1[7] == 1.0f);
  CHECK(row(2) == std::vector<float>{1.0f, static_cast<float>(190.0 / 600.0), 0, 1, 0, 0, 0, 1});
  const std::vector<float> r3 = row(3);
  CHECK(r3[2] == 1.0f);
  CHECK(r3[5] == 1.0f);
  CHECK(r3[6] == doctest::Approx(2.0));  // on the ramp: 200 m to the lane's end over its 100 m
  CHECK(r3[7] == 0.0f);
  CHECK(row(4) == std::vector<float>(8, 0.0f));

  CHECK(o.mask(0) == 0);
  CHECK(o.mask(1) == 1);
  CHECK(o.mask(2) == 1);
  CHECK(o.mask(3) == 0);
  CHECK(o.mask(4) == 0);
  CHECK(o.mask(5) == 0);
  for (int i : {0, 1, 2, 3, 5}) CHECK(o.adjacency(i, i) == 1);
  CHECK(o.adjacency(4, 4) == 0);
  CHECK(o.adjacency(1, 2) == 1);  // AV–AV at any distance
  CHECK(o.adjacency(2, 1) == 1);
  CHECK(o.adjacency(0, 2) == 1);  // AV–HV 40 m apart
  CHECK(o.adjacency(2, 5) == 1);  // 20 m
  CHECK(o.adjacency(1, 5) == 0);  // 80 m
  CHECK(o.adjacency(1, 3) == 0);  // 150 m
  CHECK(o.adjacency(0, 5) == 0);  // HV–HV: never
  CHECK(o.adjacency(1, 4) == 0);  // a left slot: no edge
  CHECK(o.adjacency.sum() == 5 + 2 * 3);
}

TEST_CASE("merge reward: five terms weighted, the zone's speed level, and the per-AV split sums to the total") {
  MergeScenarioConfig c;
  c.zone_before = c.zone_after = 100.0;  // zone [100, 400]
  c.weights = MergeRewardWeights{2.0, 3.0, 5.0, 7.0, 0.5};
  c.speed_term = MergeSpeedTerm::level;
  Table t;
  put(t, 0, {true, true, 290.0, 1, 12.0});    // AV that merged and changed lane
  put(t, 1, {true, false, 120.0, 1, 24.0});   // AV, hard brake
  put(t, 2, {false, true, 280.0, 1, 18.0});   // HV merged, collided
  put(t, 3, {false, false, 450.0, 2, 30.0});  // HV out of the zone, hard brake
  put(t, 4, {true, false, 50.0, 2, 30.0});    // AV out of the zone, collided, changed lane
  put(t, 5, {true, false, 0.0, 1, 0.0});
  t.status[5] = SlotStatus::left;  // an AV that left: its hard brake is shared
  t.merged[0] = t.lane_changed[0] = true;
  t.hard_brake[1] = true;
  t.merged[2] = t.collided[2] = true;
  t.hard_brake[3] = true;
  t.collided[4] = t.lane_changed[4] = true;
  t.hard_brake[5] = true;
  t.lane_changed[2] = true;  // an HV's lane change is no AV's

  const MergeRewardTerms r = compute_merge_reward(t, geometry(), c, 2);
  CHECK(r.speed == doctest::Approx((12.0 + 24.0 + 18.0) / 3.0 / 30.0));  // 0.6
  CHECK(r.merges == 2.0);
  CHECK(r.collision == 2.0);
  CHECK(r.emergency_brake == 3.0);
  CHECK(r.lane_change == 2.0);
  CHECK(r.total == doctest::Approx(2.0 * 0.6 + 3.0 * 2 - 5.0 * 2 - 7.0 * 3 - 0.5 * 2));

  Eigen::Array<double, Sizes::num_nodes, 1> a;
  a.setConstant(9.0);
  compute_merge_agent_rewards(t, geometry(), c, a);
  // Shared over the 3 AVs present: speed 2·0.6, the HV's merge 3, its collision −5, the HV's
  // and the left AV's brakes −14.
  const double shared = (1.2 + 3.0 - 5.0 - 14.0) / 3.0;
  CHECK(a(0) == doctest::Approx(shared + 3.0 - 0.5));
  CHECK(a(1) == doctest::Approx(shared - 7.0));
  CHECK(a(4) == doctest::Approx(shared - 5.0 - 0.5));
  for (int i : {2, 3, 5, 6, 63}) CHECK(a(i) == 0.0);
  CHECK(a.sum() == doctest::Approx(r.total));

  Table none;
  put(none, 0, {false, false, 1000.0, 1, 10.0});  // no AV, outside the zone
  CHECK(compute_merge_reward(none, geometry(), c, 0).speed == 0.0);
  compute_merge_agent_rewards(none, geometry(), c, a);
  CHECK(a.abs().sum() == 0.0);
}

TEST_CASE("merge reward: agent_share=nearby gives each vehicle's part to the AVs within sensing range") {
  MergeScenarioConfig c;  // main limit 30 m/s, step 0.1 s, the zone the whole road, sensing range 50 m
  CHECK(c.agent_share == MergeAgentShare::even);
  c.agent_share = MergeAgentShare::nearby;
  c.weights = MergeRewardWeights{2.0, 3.0, 5.0, 7.0, 0.5};
  Table t;
  put(t, 0, {true, false, 100.0, 1, 15.0});   // AV losing 0.05 s: shared with AV 1, 30 m away
  put(t, 1, {true, false, 130.0, 1, 30.0});   // AV, hard brake (its own)
  put(t, 2, {false, true, 160.0, 1, 0.0});    // HV stopped (0.1 s) and merged: AV 1's alone (AV 0 is 60 m away)
  put(t, 3, {false, false, 400.0, 2, 30.0});  // HV, hard brake, no AV within 50 m: everyone's
  put(t, 4, {true, false, 450.0, 2, 24.0});   // AV losing 0.02 s, its own; 50 m from HV 3 is not within
  put(t, 5, {true, false, 0.0, 1, 0.0});
  t.status[5] = SlotStatus::left;  // an AV that left: its hard brake is everyone's
  t.hard_brake[1] = t.hard_brake[3] = t.hard_brake[5] = true;
  t.merged[2] = true;
  t.lane_changed[4] = true;
  Eigen::Array<double, Sizes::num_nodes, 1> a;
  a.setConstant(9.0);
  compute_merge_agent_rewards(t, geometry(), c, a);
  const double everyone = (-7.0 - 7.0) / 3.0;  // HV 3's and the left AV's brakes over the 3 AVs
  CHECK(a(0) == doctest::Approx(-2.0 * 0.05 / 2 + everyone));
  CHECK(a(1) == doctest::Approx(-2.0 * 0.05 / 2 + (3.0 - 2.0 * 0.1) - 7.0 + everyone));
  CHECK(a(4) == doctest::Approx(-2.0 * 0.02 - 0.5 + everyone));
  for (int i : {2, 3, 5, 6, 63}) CHECK(a(i) == 0.0);
  CHECK(a.sum() == doctest::Approx(compute_merge_reward(t, geometry(), c, 0).total));
  Table none;
  put(none, 0, {false, false, 100.0, 1, 10.0});  // no AV: nobody's share
  compute_merge_agent_rewards(none, geometry(), c, a);
  CHECK(a.abs().sum() == 0.0);
}

TEST_CASE("merge reward: the default speed term is the zone's time loss, in vehicle-seconds") {
  MergeScenarioConfig c;  // main limit 30 m/s, step 0.1 s
  CHECK(c.speed_term == MergeSpeedTerm::loss);
  CHECK(c.zone_before == 200.0);  // the default zone is the whole road: [0, 600] here
  CHECK(c.zone_after == 300.0);
  c.zone_before = c.zone_after = 100.0;  // zone [100, 400]
  Table t;
  put(t, 0, {true, false, 290.0, 1, 12.0});   // 0.4 of the limit: loses 0.6 of a step
  put(t, 1, {false, false, 120.0, 1, 30.0});  // free flow: loses nothing
  put(t, 2, {false, false, 150.0, 1, 0.0});   // stopped: loses the whole step
  put(t, 3, {true, false, 450.0, 2, 3.0});    // out of the zone: not counted
  const MergeRewardTerms r = compute_merge_reward(t, geometry(), c, 0);
  CHECK(r.speed == doctest::Approx(-(0.6 + 0.0 + 1.0) * 0.1));
  CHECK(r.total == doctest::Approx(r.speed));
  // Twice the vehicles at the same speeds lose twice the time (the level would not move).
  put(t, 4, {false, false, 291.0, 1, 12.0});
  put(t, 5, {false, false, 121.0, 1, 30.0});
  put(t, 6, {false, false, 151.0, 1, 0.0});
  CHECK(compute_merge_reward(t, geometry(), c, 0).speed == doctest::Approx(2 * r.speed));
  Table none;
  put(none, 0, {false, false, 1000.0, 1, 10.0});  // nobody in the zone loses nothing
  CHECK(compute_merge_reward(none, geometry(), c, 0).speed == 0.0);
}

TEST_CASE("merge reward terms and metrics by name, in the logs' order") {
  MergeRewardTerms t{0.5, 1.0, 2.0, 3.0, 4.0, -9.0};
  std::vector<std::pair<std::string, double>> terms;
  for_each_term(t, [&](const char* n, double v) { terms.emplace_back(n, v); });
  CHECK(terms == std::vector<std::pair<std::string, double>>{{"reward_speed", 0.5},
                                                              {"reward_merge", 1.0},
                                                              {"penalty_collision", 2.0},
                                                              {"penalty_emergency_brake", 3.0},
                                                              {"penalty_lane_change", 4.0}});

  MergeMetrics m;
  std::vector<std::string> names;
  std::vector<double> values;
  auto collect = [&](const char* n, auto v) {
    names.emplace_back(n);
    values.push_back(static_cast<double>(v));
  };
  for_each_metric(m, collect);
  CHECK(names == std::vector<std::string>{"collisions", "emergency_brakes", "lane_changes_per_km",
                                          "lane_change_reversals", "mean_speed", "merge_success", "ramp_delay_s", "throughput_vph", "actions_keep",
                                          "actions_left", "actions_right", "actions_faster", "actions_slower",
                                          "commands_blocked"});
  for (std::size_t k = 8; k < 13; ++k) CHECK(std::isnan(values[k]));  // no action counted yet
  CHECK(values[5] == 0.0);

  m.collisions = 1;
  m.av_lane_changes = 3;
  m.av_distance_m = 1500.0;
  m.lane_change_reversals = 2;
  m.speed_sum = 200.0;
  m.speed_samples = 8;
  m.ramp_vehicles = 4;
  m.clean_merges = 3;
  m.ramp_delay_merged_s = 10.0;
  m.ramp_delay_pending_s = 6.0;
  m.arrived = 30;
  m.agent_time_s = 120.0;
  m.actions_requested[0] = 6;
  m.actions_requested[3] = 2;
  m.commands_blocked = 5;
  names.clear();
  values.clear();
  for_each_metric(m, collect);
  CHECK(values == std::vector<double>{1, 0, 2.0, 2, 25.0, 0.75, 4.0, 900.0, 0.75, 0, 0, 0.25, 0, 5});
}

TEST_CASE("merge validation: each refusal names its key") {
  CHECK(refused_key(MergeScenarioConfig{}) == "");
  MergeScenarioConfig c;
  c.av_share = 1.5;
  CHECK(refused_key(c) == "av_share");
  try {
    validate(c);
  } catch (const grl::ParameterError& e) {
    CHECK(std::string(e.what()) == "grl::sumo: MergeScenarioConfig: av_share = 1.5; expected a number in [0, 1]");
  }
  c = {};
  c.mode = ControlMode::rule_based_reference;
  CHECK(refused_key(c) == "mode");
  c = {};
  c.agent_share = MergeAgentShare::nearby;
  CHECK(refused_key(c) == "");
  c.speed_term = MergeSpeedTerm::level;
  CHECK(refused_key(c) == "agent_share");
  c = {};
  c.density = static_cast<MergeDensity>(3);
  CHECK(refused_key(c) == "density");
  c = {};
  c.main_inflow = 2500.0;
  CHECK(refused_key(c) == "main_inflow");
  c = {};
  c.ramp_inflow = -1.0;
  CHECK(refused_key(c) == "ramp_inflow");
  c = {};
  c.weights.collision = -1.0;
  CHECK(refused_key(c) == "weights.collision");
  c = {};
  c.acc_length = 5.0;
  CHECK(refused_key(c) == "acc_length");
  c = {};
  c.speed_step = 0.0;
  CHECK(refused_key(c) == "speed_step");
  c = {};
  c.sumo_options = {"--fcd-output", "x.xml", "--seed=3"};
  CHECK(refused_key(c) == "sumo_options[2]");
  c = {};
  c.work_dir = "a,b";
  CHECK(refused_key(c) == "work_dir");
}

TEST_CASE("merge density: names, inflows in force, a name outside the list refused") {
  CHECK(merge_density_from_name("easy") == MergeDensity::easy);
  CHECK(merge_density_from_name("hard") == MergeDensity::hard);
  try {
    merge_density_from_name("jam");
    FAIL("\"jam\" was accepted");
  } catch (const grl::ParameterError& e) {
    CHECK(e.key() == "density");
    CHECK(std::string(e.what()) == "grl::sumo: MergeScenarioConfig: density = \"jam\"; expected one of easy, medium, hard");
  }
  MergeScenarioConfig c;
  CHECK(c.density == MergeDensity::medium);
  CHECK(effective_main_inflow(c) == 1500.0);
  CHECK(effective_ramp_inflow(c) == 500.0);
  c.density = MergeDensity::easy;
  CHECK(effective_main_inflow(c) == 800.0);
  CHECK(effective_ramp_inflow(c) == 300.0);
  c.density = MergeDensity::hard;
  CHECK(effective_main_inflow(c) == 2000.0);
  CHECK(effective_ramp_inflow(c) == 900.0);
  c.main_inflow = 1000.0;  // a key given overrides the density's value
  CHECK(effective_main_inflow(c) == 1000.0);
  CHECK(effective_ramp_inflow(c) == 900.0);
}

TEST_CASE("merge flows: counts by av_share, rates in proportion, AV flows half a headway later") {
  const MergeCounts n = merge_counts(48, 16, 0.3);  // 14.4 -> 14, 4.8 -> 5
  CHECK(n.main_av == 14);
  CHECK(n.main_hv == 34);
  CHECK(n.ramp_av == 5);
  CHECK(n.ramp_hv == 11);
  MergeScenarioConfig c;  // medium: 1500 veh/h a lane on 2 lanes, 500 veh/h on the ramp
  const std::string routes = detail::merge_routes_xml(c, n, 2);
  auto has = [&](const std::string& s) { return routes.find(s) != std::string::npos; };
  CHECK(has("<flow id=\"main_hv\" type=\"hv\" route=\"main\" begin=\"0\" vehsPerHour=\"2125\" number=\"34\" departLane=\"random\""));
  CHECK(has("<flow id=\"main_av\" type=\"av\" route=\"main\" begin=\"0.6\" vehsPerHour=\"875\" number=\"14\""));
  CHECK(has("<flow id=\"ramp_hv\" type=\"hv\" route=\"ramp\" begin=\"0\" vehsPerHour=\"343.75\" number=\"11\" departLane=\"0\""));
  CHECK(has("<flow id=\"ramp_av\" type=\"av\" route=\"ramp\" begin=\"3.6\" vehsPerHour=\"156.25\" number=\"5\""));
  CHECK(routes.find("main_av") < routes.find("ramp_av"));  // sorted by begin
  const std::string none = detail::merge_routes_xml(c, merge_counts(48, 16, 0.0), 2);
  CHECK(none.find("_av\"") == std::string::npos);
  const std::string connections = detail::merge_connection_xml(2);
  CHECK(connections.find("from=\"in\" to=\"acc\" fromLane=\"1\" toLane=\"2\"") != std::string::npos);
  CHECK(connections.find("from=\"ramp\" to=\"acc\" fromLane=\"0\" toLane=\"0\"") != std::string::npos);
  CHECK(connections.find("from=\"acc\" to=\"out\" fromLane=\"0\"") == std::string::npos);  // the acceleration lane ends
}

TEST_CASE("merge lane IDs: normal edges parsed, junction lanes marked, others unknown") {
  using detail::classify_merge_lane;
  using detail::MergeRoad;
  CHECK(classify_merge_lane("acc_2").road == MergeRoad::acc);
  CHECK(classify_merge_lane("acc_2").index == 2);
  CHECK(classify_merge_lane("in_0").road == MergeRoad::in);
  CHECK(classify_merge_lane("out_1").index == 1);
  CHECK(classify_merge_lane("ramp_0").road == MergeRoad::ramp);
  CHECK(classify_merge_lane(":merge_0_1").road == MergeRoad::internal);
  CHECK(classify_merge_lane("highway_0").road == MergeRoad::unknown);
  CHECK(classify_merge_lane("acc_").road == MergeRoad::unknown);
  CHECK(classify_merge_lane("acc_1x").road == MergeRoad::unknown);
  CHECK(classify_merge_lane("acc").road == MergeRoad::unknown);
}
