// A row of train.csv / test.csv: its columns, the values a log writes and the row read back
// all come from one field table (episode_row.hpp).

#include "episode_row.hpp"
#include "scratch_dir.hpp"

#include <grl/io/metrics_log.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

using namespace grl::train;

TEST_CASE("the columns are the logs' header, in their order") {
  const std::vector<std::string> expected{
      "episode",      "reward",           "reward_intention", "reward_speed",   "penalty_lane_change",
      "penalty_collision", "loss",        "average_q",        "steps",          "own_ramp_exits",
      "wrong_exits",  "collisions",       "actions_left",     "actions_straight", "actions_right",
      "commands_blocked", "epsilon",      "wall_seconds"};
  CHECK(episode_columns() == expected);
  CHECK(episode_column_count == expected.size());
}

TEST_CASE("a row written by a MetricsLog reads back equal, empty cells as NaN") {
  grl_test::ScratchDir dir("episode-row");
  EpisodeRow row;
  row.episode = 7;
  row.reward = 1234.5;
  row.reward_intention = -0.25;
  row.reward_speed = 1.0 / 3.0;
  row.penalty_lane_change = 12;
  row.average_q = 2.75;  // loss stays NaN: no update
  row.steps = 852;
  row.own_ramp_exits = 19;
  row.wrong_exits = 1;
  row.actions_left = 0.125;
  row.actions_straight = 0.5;
  row.actions_right = 0.375;
  row.commands_blocked = 3;
  row.epsilon = 0.3;
  row.wall_seconds = 0.0625;
  {
    grl::io::MetricsLog log(dir.path(), "train", episode_columns());
    log.write(row_values(row));
  }
  std::ifstream in(dir.path() / "train.csv");
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  const EpisodeRow back = parse_episode_row(line);
  CHECK(back.episode == 7);
  CHECK(back.reward == 1234.5);
  CHECK(back.reward_intention == -0.25);
  CHECK(back.reward_speed == 1.0 / 3.0);  // to_chars / from_chars round-trip exactly
  CHECK(back.penalty_lane_change == 12);
  CHECK(std::isnan(back.loss));
  CHECK(back.average_q == 2.75);
  CHECK(back.steps == 852);
  CHECK(back.own_ramp_exits == 19);
  CHECK(back.wrong_exits == 1);
  CHECK(back.collisions == 0);
  CHECK(back.actions_left == 0.125);
  CHECK(back.actions_straight == 0.5);
  CHECK(back.actions_right == 0.375);
  CHECK(back.commands_blocked == 3);
  CHECK(back.epsilon == 0.3);
  CHECK(back.wall_seconds == 0.0625);
}

TEST_CASE("a line that is not a row is refused naming the column") {
  const std::string good = "1,2,0,0,0,0,,,5,0,0,0,,,,0,0,1";
  CHECK(parse_episode_row(good).steps == 5);
  CHECK_THROWS_WITH_AS(parse_episode_row("1,x,0,0,0,0,,,5,0,0,0,,,,0,0,1"),
                       doctest::Contains("column 'reward' holds 'x'"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(parse_episode_row("1,2,0"), doctest::Contains("no field for column"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(parse_episode_row(good + ",9"), doctest::Contains("more than 18 fields"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(parse_episode_row("1.5,2,0,0,0,0,,,5,0,0,0,,,,0,0,1"),
                       doctest::Contains("column 'episode' holds '1.5'"), std::invalid_argument);
}
