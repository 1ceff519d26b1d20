#pragma once
// One row of train.csv / test.csv (and the JSONL twins): its columns listed once, in order,
// by the field table for_each_column. The run's own columns frame the scenario's: its reward
// terms (for_each_term, summed over the episode) and its metrics (for_each_metric), so a
// scenario's columns come from the scenario, and the column names, the values a log writes
// and a row read back from a CSV line all come from one table.

#include <grl/io/metrics_log.hpp>

#include <array>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace grl::train {

/// The number of reward terms scenario `S` names.
template <class S>
inline constexpr std::size_t term_count = [] {
  std::size_t n = 0;
  for_each_term(typename S::reward_terms_type{}, [&](std::string_view, double) { ++n; });
  return n;
}();

template <class S>
struct EpisodeRow {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();  ///< an empty cell
  std::int64_t episode = 0;  ///< 1-based within its phase
  double reward = 0.0;       ///< sum over the episode's agent steps of the weighted reward
  /// The scenario's unweighted terms summed over the episode (reward = Σ w·term).
  std::array<double, term_count<S>> terms{};
  double loss = nan;       ///< mean over the episode's updates; empty without one
  double average_q = nan;  ///< mean max-Q of the greedy acts; empty without one
  std::int64_t steps = 0;  ///< agent steps (the warm-up is not counted)
  typename S::metrics_type metrics{};  ///< the environment's at the episode's end
  double epsilon = 0.0;    ///< ε at the episode's end (1 during the random phase)
  double wall_seconds = 0.0;

  /// Adds one step's reward terms to `terms`.
  void add_terms(const typename S::reward_terms_type& t) {
    std::size_t i = 0;
    for_each_term(t, [&](std::string_view, double value) { terms[i++] += value; });
  }
};

/// The field table of a row: `v(column name, value)` for every column, in the logs' order;
/// values are std::int64_t or double.
template <class S, class Visitor>
constexpr void for_each_column(const EpisodeRow<S>& r, Visitor&& v) {
  v("episode", r.episode);
  v("reward", r.reward);
  std::size_t i = 0;
  for_each_term(typename S::reward_terms_type{}, [&](std::string_view name, double) { v(name, r.terms[i++]); });
  v("loss", r.loss);
  v("average_q", r.average_q);
  v("steps", r.steps);
  for_each_metric(r.metrics, v);
  v("epsilon", r.epsilon);
  v("wall_seconds", r.wall_seconds);
}

template <class S>
inline constexpr std::size_t episode_column_count = [] {
  std::size_t n = 0;
  for_each_column(EpisodeRow<S>{}, [&](std::string_view, const auto&) { ++n; });
  return n;
}();

template <class S>
std::vector<std::string> episode_columns() {
  std::vector<std::string> names;
  for_each_column(EpisodeRow<S>{}, [&](std::string_view name, const auto&) { names.emplace_back(name); });
  return names;
}

/// The row as the values a MetricsLog writes, in column order.
template <class S>
std::array<io::MetricValue, episode_column_count<S>> row_values(const EpisodeRow<S>& row) {
  std::array<io::MetricValue, episode_column_count<S>> out{};
  std::size_t i = 0;
  for_each_column(row, [&](std::string_view, const auto& value) { out[i++] = io::MetricValue(value); });
  return out;
}

/// The cells of one CSV line of scenario S's log, typed as the columns are (integer or real;
/// an empty field is a NaN real, as the log writes it). Throws std::invalid_argument naming
/// the column of a field that is not a number of its type, or a line of the wrong width.
template <class S>
std::vector<io::MetricValue> parse_episode_row(std::string_view line) {
  std::vector<io::MetricValue> cells;
  std::size_t begin = 0;
  for_each_column(EpisodeRow<S>{}, [&](std::string_view name, const auto& like) {
    if (begin > line.size()) throw std::invalid_argument("episode row: no field for column '" + std::string(name) + "'");
    const std::size_t comma = line.find(',', begin);
    const std::string_view field = line.substr(begin, comma == std::string_view::npos ? std::string_view::npos : comma - begin);
    begin = comma == std::string_view::npos ? line.size() + 1 : comma + 1;
    using T = std::remove_cvref_t<decltype(like)>;
    T value{};
    if constexpr (std::is_floating_point_v<T>) {
      if (field.empty()) {
        cells.emplace_back(EpisodeRow<S>::nan);
        return;
      }
    }
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (ec != std::errc() || end != field.data() + field.size())
      throw std::invalid_argument("episode row: column '" + std::string(name) + "' holds '" + std::string(field) +
                                  "', expected a number");
    cells.emplace_back(value);
  });
  if (begin <= line.size())
    throw std::invalid_argument("episode row: more than " + std::to_string(cells.size()) + " fields in '" +
                                std::string(line) + "'");
  return cells;
}

}  // namespace grl::train
