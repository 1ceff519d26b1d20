#pragma once
// One row of train.csv / test.csv (and the JSONL twins): its columns listed once, in order,
// by the field table for_each_column; the column names, the values a log writes and the row
// read back from a CSV line all come from it.

#include <grl/io/metrics_log.hpp>

#include <array>
#include <charconv>
#include <concepts>
#include <limits>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace grl::train {

struct EpisodeRow {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();  ///< an empty cell
  std::int64_t episode = 0;  ///< 1-based within its phase
  double reward = 0.0;       ///< sum over the episode's agent steps of the weighted reward
  // The unweighted terms summed over the episode (reward = Σ w·term).
  double reward_intention = 0.0;
  double reward_speed = 0.0;
  double penalty_lane_change = 0.0;
  double penalty_collision = 0.0;
  double loss = nan;       ///< mean over the episode's updates; empty without one
  double average_q = nan;  ///< mean max-Q of the greedy acts; empty without one
  std::int64_t steps = 0;           ///< agent steps (the warm-up is not counted)
  std::int64_t own_ramp_exits = 0;
  std::int64_t wrong_exits = 0;
  std::int64_t collisions = 0;
  // Shares of the actions requested for AVs that could act (sum 1); empty when SUMO steers.
  double actions_left = nan;
  double actions_straight = nan;
  double actions_right = nan;
  std::int64_t commands_blocked = 0;  ///< lane changes dropped by the rl_safe filter
  double epsilon = 0.0;             ///< ε at the episode's end (1 during the random phase)
  double wall_seconds = 0.0;
};

/// The field table of a row: `v(column name, member)` for every column, in the logs' order.
template <class Row, class Visitor>
  requires std::same_as<std::remove_const_t<Row>, EpisodeRow>
constexpr void for_each_column(Row& r, Visitor&& v) {
  v("episode", r.episode);
  v("reward", r.reward);
  v("reward_intention", r.reward_intention);
  v("reward_speed", r.reward_speed);
  v("penalty_lane_change", r.penalty_lane_change);
  v("penalty_collision", r.penalty_collision);
  v("loss", r.loss);
  v("average_q", r.average_q);
  v("steps", r.steps);
  v("own_ramp_exits", r.own_ramp_exits);
  v("wrong_exits", r.wrong_exits);
  v("collisions", r.collisions);
  v("actions_left", r.actions_left);
  v("actions_straight", r.actions_straight);
  v("actions_right", r.actions_right);
  v("commands_blocked", r.commands_blocked);
  v("epsilon", r.epsilon);
  v("wall_seconds", r.wall_seconds);
}

inline constexpr std::size_t episode_column_count = [] {
  std::size_t n = 0;
  const EpisodeRow row;
  for_each_column(row, [&](std::string_view, const auto&) { ++n; });
  return n;
}();

inline std::vector<std::string> episode_columns() {
  std::vector<std::string> names;
  const EpisodeRow row;
  for_each_column(row, [&](std::string_view name, const auto&) { names.emplace_back(name); });
  return names;
}

/// The row as the values a MetricsLog writes, in column order.
inline std::array<io::MetricValue, episode_column_count> row_values(const EpisodeRow& row) {
  std::array<io::MetricValue, episode_column_count> out{};
  std::size_t i = 0;
  for_each_column(row, [&](std::string_view, const auto& value) { out[i++] = io::MetricValue(value); });
  return out;
}

/// A row from one CSV line of a log (the header's order; an empty field is NaN, as the log
/// writes it). Throws std::invalid_argument naming the column of a field that is not a number.
inline EpisodeRow parse_episode_row(std::string_view line) {
  EpisodeRow row;
  std::size_t begin = 0, fields = 0;
  for_each_column(row, [&](std::string_view name, auto& value) {
    if (begin > line.size()) throw std::invalid_argument("episode row: no field for column '" + std::string(name) + "'");
    const std::size_t comma = line.find(',', begin);
    const std::string_view field = line.substr(begin, comma == std::string_view::npos ? std::string_view::npos : comma - begin);
    begin = comma == std::string_view::npos ? line.size() + 1 : comma + 1;
    ++fields;
    using T = std::remove_reference_t<decltype(value)>;
    if constexpr (std::is_floating_point_v<T>) {
      if (field.empty()) {
        value = EpisodeRow::nan;
        return;
      }
    }
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (ec != std::errc() || end != field.data() + field.size())
      throw std::invalid_argument("episode row: column '" + std::string(name) + "' holds '" + std::string(field) +
                                  "', expected a number");
  });
  if (begin <= line.size())
    throw std::invalid_argument("episode row: more than " + std::to_string(fields) + " fields in '" +
                                std::string(line) + "'");
  return row;
}

}  // namespace grl::train
