// The generated network, checked through libsumo: edges, lanes, lengths, ramp connections,
// and the netconvert cache.
#include "sumo_test_support.hpp"

#include <libsumo/Edge.h>
#include <libsumo/Lane.h>

#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <string>

using grl_test::Env;

TEST_CASE("generated network: edges, lane counts, lengths, only lane 0 leads to each off-ramp") {
  const auto config = grl_test::sumo_config("network");
  Env env(config);
  env.reset(1);

  auto edges = libsumo::Edge::getIDList();
  edges.erase(std::remove_if(edges.begin(), edges.end(), [](const std::string& e) { return e[0] == ':'; }), edges.end());
  std::sort(edges.begin(), edges.end());
  CHECK(edges == std::vector<std::string>{"highway_0", "highway_1", "highway_2", "off_ramp_0", "off_ramp_1"});
  for (int k = 0; k < 3; ++k) CHECK(libsumo::Edge::getLaneNumber("highway_" + std::to_string(k)) == 3);
  for (int r = 0; r < 2; ++r) CHECK(libsumo::Edge::getLaneNumber("off_ramp_" + std::to_string(r)) == 1);
  CHECK(libsumo::Lane::getMaxSpeed("highway_1_2") == doctest::Approx(config.highway_speed_limit));
  CHECK(libsumo::Lane::getMaxSpeed("off_ramp_0_0") == doctest::Approx(config.ramp_speed_limit));

  // Junction shapes shorten the edges; along the through road (edges + internal lanes) the
  // highway is as long as configured, and each junction sits around its ramp's position.
  CHECK(env.road_length() == doctest::Approx(config.highway_length).epsilon(0.002));
  const double seg[3] = {config.ramp_positions[0], config.ramp_positions[1] - config.ramp_positions[0],
                         config.highway_length - config.ramp_positions[1]};
  for (int k = 0; k < 3; ++k) {
    const double len = libsumo::Lane::getLength("highway_" + std::to_string(k) + "_0");
    CHECK(len <= seg[k]);
    CHECK(len >= seg[k] - 30.0);
  }
  for (int r = 0; r < 2; ++r) {
    const double ramp = config.ramp_positions[static_cast<std::size_t>(r)];
    CHECK(env.junction_offset(r + 1) < ramp);
    CHECK(env.highway_edge_offset(r + 1) > ramp);
    const double len = libsumo::Lane::getLength("off_ramp_" + std::to_string(r) + "_0");
    CHECK(len <= config.ramp_length);
    CHECK(len >= config.ramp_length - 30.0);
  }

  // Connections: on the edge before ramp r only lane 0 reaches off_ramp_r; every lane goes on.
  for (int r = 0; r < 2; ++r) {
    const std::string edge = "highway_" + std::to_string(r);
    const std::string ramp = "off_ramp_" + std::to_string(r) + "_0";
    for (int lane = 0; lane < 3; ++lane) {
      bool to_ramp = false, onward = false;
      for (const auto& link : libsumo::Lane::getLinks(edge + "_" + std::to_string(lane))) {
        to_ramp = to_ramp || link.approachedLane == ramp;
        onward = onward || link.approachedLane.rfind("highway_" + std::to_string(r + 1), 0) == 0;
      }
      CAPTURE(edge);
      CAPTURE(lane);
      CHECK(to_ramp == (lane == 0));
      CHECK(onward);
    }
  }
}

TEST_CASE("netconvert runs once per set of values: the network is cached by their hash") {
  namespace fs = std::filesystem;
  auto config = grl_test::sumo_config("network_cache");
  fs::remove_all(config.work_dir);
  const auto first = grl::sumo::prepare_scenario_files(config, {});
  CHECK_FALSE(first.network_from_cache);
  const auto stamp = fs::last_write_time(first.network);
  const auto again = grl::sumo::prepare_scenario_files(config, {});
  CHECK(again.network_from_cache);
  CHECK(again.network == first.network);
  CHECK(fs::last_write_time(again.network) == stamp);
  // Values that only change routes reuse the network; geometry changes make a new one.
  config.hv_inflow = 0.25;
  const auto routes_only = grl::sumo::prepare_scenario_files(config, {});
  CHECK(routes_only.network_from_cache);
  CHECK(routes_only.routes != first.routes);
  config.ramp_positions = {220.0, 400.0};
  const auto moved = grl::sumo::prepare_scenario_files(config, {});
  CHECK_FALSE(moved.network_from_cache);
  CHECK(moved.network_hash != first.network_hash);
  CHECK(fs::exists(moved.network));
  // And the environment built on the cached files runs.
  Env env(grl_test::sumo_config("network_cache"));
  CHECK(env.files().network_from_cache);
  env.reset(3);
  CHECK(env.simulation_step() == env.config().warmup_steps);
  CHECK(env.metrics().departed_hv > 0);
}
