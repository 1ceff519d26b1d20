#pragma once
// The merge's road names and their parsing: SUMO reports where a vehicle is as a lane ID
// string ("acc_1", ":merge_0_0"); these turn a normal edge's into (road, lane) without allocating.

#include <charconv>
#include <cstdint>
#include <string_view>

namespace grl::sumo::detail {

enum class MergeRoad : std::uint8_t { ramp, in, acc, out, internal, unknown };

struct MergeLane {
  MergeRoad road = MergeRoad::unknown;
  int index = -1;  ///< SUMO's lane index on a normal edge
};

/// Classifies SUMO's lane ID "<edge>_<index>" of the merge's edges; every ':' lane is
/// `internal` (the caller knows which from the network's links). No allocation.
inline MergeLane classify_merge_lane(std::string_view id) {
  if (!id.empty() && id.front() == ':') return {MergeRoad::internal, -1};
  const std::size_t cut = id.rfind('_');
  if (cut == std::string_view::npos) return {};
  int index = -1;
  const char* end = id.data() + id.size();
  const auto [ptr, ec] = std::from_chars(id.data() + cut + 1, end, index);
  if (ec != std::errc{} || ptr != end || cut + 1 == id.size()) return {};
  const std::string_view edge = id.substr(0, cut);
  if (edge == "ramp") return {MergeRoad::ramp, index};
  if (edge == "in") return {MergeRoad::in, index};
  if (edge == "acc") return {MergeRoad::acc, index};
  if (edge == "out") return {MergeRoad::out, index};
  return {};
}

}  // namespace grl::sumo::detail
