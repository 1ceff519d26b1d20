// A row of train.csv / test.csv: its columns, the values a log writes and the row read back
// all come from one field table (episode_row.hpp).

#include "episode_row.hpp"

#include <grl/sumo/ramp/scenario.hpp>
#include "scratch_dir.hpp"

#include <grl/io/metrics_log.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

using namespace grl::train;

using Ramp = grl::sumo::RampScenario<grl::sumo::PaperRampSizes>;
using Row = EpisodeRow<Ramp>;

TEST_CASE("the ramp's columns are the logs' header, in their order") {
  const std::vector<std::string> expected{
      "episode",      "reward",           "reward_intention", "reward_speed",   "penalty_lane_change",
      "penalty_collision", "loss",        "average_q",        "steps",          "own_ramp_exits",
      "wrong_exits",  "collisions",       "actions_left",     "actions_straight", "actions_right",
      "commands_blocked", "emergency_brakes", "lane_changes_per_km", "lane_change_reversals", "mean_speed",
      "epsilon",      "wall_seconds"};
  CHECK(episode_columns<Ramp>() == expected);
  CHECK(episode_column_count<Ramp> == expected.size());
}

TEST_CASE("a row written by a MetricsLog reads back equal, integers as integers, empty cells as NaN") {
  grl_test::ScratchDir dir("episode-row");
  Row row;
  row.episode = 7;
  row.reward = 1234.5;
  row.terms = {-0.25, 1.0 / 3.0, 12, 0};
  row.average_q = 2.75;  // loss stays NaN: no update
  row.steps = 852;
  row.metrics.own_ramp_exits = 19;
  row.metrics.highway_end_exits = 1;
  row.metrics.actions_requested[0] = 1;  // shares 0.125, 0.5, 0.375
  row.metrics.actions_requested[1] = 4;
  row.metrics.actions_requested[2] = 3;
  row.metrics.commands_blocked = 3;
  row.metrics.emergency_brakes = 2;
  row.metrics.av_lane_changes = 5;
  row.metrics.av_distance_m = 2500.0;  // 2 per km
  row.metrics.lane_change_reversals = 4;
  row.metrics.speed_sum = 30.0;
  row.metrics.speed_samples = 4;
  row.epsilon = 0.3;
  row.wall_seconds = 0.0625;
  {
    grl::io::MetricsLog log(dir.path(), "train", episode_columns<Ramp>());
    log.write(row_values(row));
  }
  std::ifstream in(dir.path() / "train.csv");
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  const auto back = parse_episode_row<Ramp>(line);
  const std::vector<double> expected{7, 1234.5, -0.25, 1.0 / 3.0, 12, 0, NAN, 2.75, 852, 19, 1, 0,
                                     0.125, 0.5, 0.375, 3, 2, 2.0, 4, 7.5, 0.3, 0.0625};
  REQUIRE(back.size() == expected.size());
  const std::vector<bool> integer{true, false, false, false, false, false, false, false, true, true, true, true,
                                  false, false, false, true, true, false, true, false, false, false};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    CAPTURE(i);
    CHECK(back[i].is_integer() == integer[i]);
    const double v = back[i].is_integer() ? static_cast<double>(back[i].integer()) : back[i].real();
    if (std::isnan(expected[i])) {
      CHECK(std::isnan(v));
    } else {
      CHECK(v == expected[i]);  // to_chars / from_chars round-trip exactly
    }
  }
}

TEST_CASE("a line that is not a row is refused naming the column") {
  const std::string good = "1,2,0,0,0,0,,,5,0,0,0,,,,0,0,0,0,0,0,1";
  CHECK(parse_episode_row<Ramp>(good)[8].integer() == 5);
  CHECK_THROWS_WITH_AS(parse_episode_row<Ramp>("1,x,0,0,0,0,,,5,0,0,0,,,,0,0,0,0,0,0,1"),
                       doctest::Contains("column 'reward' holds 'x'"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(parse_episode_row<Ramp>("1,2,0"), doctest::Contains("no field for column"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(parse_episode_row<Ramp>(good + ",9"), doctest::Contains("more than 22 fields"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(parse_episode_row<Ramp>("1.5,2,0,0,0,0,,,5,0,0,0,,,,0,0,0,0,0,0,1"),
                       doctest::Contains("column 'episode' holds '1.5'"), std::invalid_argument);
}
